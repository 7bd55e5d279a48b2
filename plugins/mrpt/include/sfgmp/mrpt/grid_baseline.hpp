#pragma once
/// \file grid_baseline.hpp
/// \brief MRPT's occupancy grid (COccupancyGridMap2D) fed the same scans as a Hilbert map: the
/// baseline of the map benchmark (issue 2).

#include "sfgmp/dataset.hpp"
#include "sfgmp/occupancy_field.hpp"
#include "sfgmp/mrpt/mrpt_namespace.hpp"
#include "sfgmp/option_table.hpp"

#include <mrpt/maps/COccupancyGridMap2D.h>

#include <Eigen/Core>

#include <vector>

namespace sfgmp::mrpt {

/// \brief How the baseline grid is built. Everything not listed keeps MRPT 2.5's default
/// (COccupancyGridMap2D::TInsertionOptions: simple rays, no beam widening, decimation 1,
/// horizontalTolerance 0.05 deg, cells updated with certainty 0.65 — occupied cells with
/// three times that log-odds).
///
/// No-return beams (range >= LaserScan::maxRange) are passed to MRPT as invalid ranges, and
/// MRPT's default (considerInvalidRangesAsFreeSpace = true) applies; measured on MRPT 2.5.8
/// (test/mrpt): the cells along such a beam become free up to min(rangeLimit, r / 2), r the last
/// valid range before it in beam order (rangeLimit before the first valid beam), and no cell is
/// marked occupied. A return beyond rangeLimit is truncated there: the cells up to rangeLimit
/// become free, none occupied.
///
/// exactBeamAngles: MRPT 2.5's COccupancyGridMap2D traces beam i of an N-beam scan at
/// -aperture/2 + i aperture/N, whereas CObservation2DRangeScan::getScanAngle (and every other
/// MRPT consumer) puts it at -aperture/2 + i aperture/(N - 1); for a 180-beam, 179-degree scan
/// the last beams land 1 degree off (17 cm at 10 m). When true, each scan handed to the grid
/// has its aperture and sensor yaw adjusted so that the traced rays are the scan's true beams;
/// false feeds MRPT the scan as getScanAngle describes it, MRPT's quirk included.
///
/// Fields: OptionTable<mrpt::GridBaselineOptions> below.
struct GridBaselineOptions {
  double resolution = 0.05;
  double rangeLimit = 40.0;
  bool invalidRangesAsFree = true;
  double updateCertainty = 0.65;
  bool exactBeamAngles = true;

  /// \brief Throws InvalidArgument naming the first option out of range.
  void validate() const;
};

}  // namespace sfgmp::mrpt

namespace sfgmp {

/// \brief The fields of mrpt::GridBaselineOptions.
template <>
struct OptionTable<mrpt::GridBaselineOptions> {
  static constexpr const char* name = "GridBaselineOptions";
  template <class V>
  static void visit(V&& v) {
    using O = mrpt::GridBaselineOptions;
    v(field("resolution", &O::resolution, "m", "cell size").positive());
    v(field("rangeLimit", &O::rangeLimit, "m", "insertionOptions.maxDistanceInsertion")
          .positive());
    v(field("invalidRangesAsFree", &O::invalidRangesAsFree, "",
            "insertionOptions.considerInvalidRangesAsFreeSpace (MRPT default: true)"));
    v(field("updateCertainty", &O::updateCertainty, "",
            "insertionOptions.maxOccupancyUpdateCertainty (MRPT default: 0.65)")
          .inOpenRange(0.5, 1));
    v(field("exactBeamAngles", &O::exactBeamAngles, "",
            "trace each scan's true beam angles (true) or MRPT's i aperture / N layout (false); "
            "see the struct comment"));
  }
};

}  // namespace sfgmp

namespace sfgmp::mrpt {

inline void GridBaselineOptions::validate() const { validateFields(*this); }

/// \brief An MRPT occupancy grid built from sfgmp laser scans, queried like a Hilbert map.
class OccupancyGridBaseline {
 public:
  /// \brief An empty grid (every cell 0.5) covering `bounds`; MRPT grows it when a scan
  /// reaches outside. Throws InvalidArgument on an empty box or a non-positive resolution.
  OccupancyGridBaseline(const Box<2>& bounds, const GridBaselineOptions& options = {});

  /// \brief Inserts every scan at its pose (toMrptScan, then COccupancyGridMap2D::
  /// insertObservation); returns the wall-clock seconds spent inside MRPT's insertion.
  /// Throws InvalidArgument naming the scan MRPT cannot represent.
  double insert(const std::vector<LaserScan>& scans);

  /// \brief Total seconds spent in insert() so far.
  double insertionSeconds() const { return insertionSeconds_; }
  /// \brief Scans MRPT accepted so far.
  long insertedScans() const { return insertedScans_; }

  /// \brief Occupancy probability of the cell holding each row of `points`, into `p` (size N).
  ///
  /// MRPT's cells hold the probability of being *free* (getPos: 1 free, 0 occupied; see
  /// COccupancyGridMap2D::isStaticCell), so this is 1 - getPos(x, y): 1 occupied, 0 free, the
  /// same sense as a Hilbert map's p(x). Cells never observed, and points outside the grid,
  /// give 0.5.
  void probabilities(const Eigen::Ref<const PointSet<2>>& points,
                     Eigen::Ref<Eigen::VectorXd> p) const;
  /// \brief probabilities() into a new vector.
  Eigen::VectorXd probabilities(const Eigen::Ref<const PointSet<2>>& points) const;

  /// \brief Look-up throughput (points/s) of 1 - getPos over `points`, on `threads` threads: the
  /// median of `repeats` timed passes. For benchmarks; never asserted in tests.
  double lookupsPerSecond(const Eigen::Ref<const PointSet<2>>& points, int threads = 1,
                          int repeats = 5) const;

  /// \brief The MRPT grid.
  const mrpt::maps::COccupancyGridMap2D& grid() const { return grid_; }
  /// \brief The options the grid was built with.
  const GridBaselineOptions& options() const { return options_; }

 private:
  GridBaselineOptions options_;
  mrpt::maps::COccupancyGridMap2D grid_;
  double insertionSeconds_ = 0;
  long insertedScans_ = 0;
};

/// \brief MRPT's grid seen as an occupancy field, so that the tools written for a Hilbert map
/// (ray casting, footprint checks) read the grid the same way: p(x) = 1 - P(free) of the cell
/// holding x (MRPT's getCell), 0.5 outside the grid, piecewise constant (gradient 0). The grid
/// is referenced, not copied: it must outlive the field, and a change to it is not seen by the
/// field's revision().
class GridOccupancyField final : public OccupancyField<2> {
 public:
  explicit GridOccupancyField(const mrpt::maps::COccupancyGridMap2D& grid) : grid_(grid) {}
  double occupancy(const Vec<2>& x) const override;
  double occupancy(const Vec<2>& x, Vec<2>& gradient) const override;
  Box<2> bounds() const override;
  /// \brief The cell size.
  double resolution() const override { return grid_.getResolution(); }

 private:
  const mrpt::maps::COccupancyGridMap2D& grid_;
};

}  // namespace sfgmp::mrpt
