#pragma once
/// \file dataset.hpp
/// \brief Labelled occupancy observations, and how laser scans become them.

#include "sfgmp/option_table.hpp"
#include "sfgmp/types.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <vector>

namespace sfgmp {

/// \brief Occupancy observations D = {x_i, y_i} (the paper's §III-A), with the scan each came from.
template <int D>
struct LabelledPoints {
  PointSet<D> points;       ///< N x D positions (m)
  Eigen::VectorXi labels;   ///< N labels: 1 occupied, 0 free
  Eigen::VectorXi scan;     ///< N scan indices (0-based, log order), -1 when not from a scan

  /// \brief Number of observations N.
  Eigen::Index size() const { return points.rows(); }
  /// \brief Resizes all three arrays to n rows (contents of kept rows preserved).
  void resize(Eigen::Index n);
  /// \brief Appends all observations of `other`.
  void append(const LabelledPoints& other);
  /// \brief The observations whose mask entry is true.
  LabelledPoints select(const std::vector<bool>& mask) const;
  /// \brief Throws InvalidArgument when sizes disagree, a label is not 0/1 or a coordinate is not
  /// finite; `what` names the data in the message.
  void validate(const char* what = "dataset") const;
  /// \brief Bounding box of the points (throws on an empty set).
  Box<D> bounds() const;
};

/// \brief One planar laser scan: a sensor pose and beams.
struct LaserScan {
  double x = 0, y = 0, theta = 0;  ///< sensor pose in the world (m, m, rad)
  std::vector<double> angles;      ///< beam angles relative to theta (rad)
  std::vector<double> ranges;      ///< measured ranges (m)
  double maxRange = 80.0;          ///< a range >= maxRange means "no return" (m)
  double timestamp = 0;            ///< s
};

/// \brief How scans are turned into labelled points (scansToPoints).
///
/// For each beam of range d (sensor at s, unit direction u):
///  - d > rangeLimit (and not a no-return beam): the beam is dropped;
///  - a return (d < maxRange): one occupied point at s + d u, and free points at
///    s + r u, r ~ U(0, d) i.i.d., their number max(1, floor(d * freePerMetre)) — with the default
///    freePerMetre = 0.5 this is the reference pipeline's max(1, floor(d / 2));
///  - no return (d >= maxRange): free points only, drawn the same way on (0, noReturnCutoff),
///    when noReturnCutoff > 0.
/// Free points closer than `freeMargin` to the return are moved off it (r <= d - freeMargin),
/// so a free label never sits on the wall it saw.
struct ScanSamplingOptions {
  double rangeLimit = 40.0;
  double freePerMetre = 0.5;
  double noReturnCutoff = 0.0;
  double freeMargin = 0.0;
  std::uint64_t seed = 0;

  /// \brief Throws InvalidArgument naming the first option out of range.
  void validate() const;
};

/// \brief The fields of ScanSamplingOptions.
template <>
struct OptionTable<ScanSamplingOptions> {
  static constexpr const char* name = "ScanSamplingOptions";
  template <class V>
  static void visit(V&& v) {
    using O = ScanSamplingOptions;
    v(field("rangeLimit", &O::rangeLimit, "m", "drop returns farther than this").positive());
    v(field("freePerMetre", &O::freePerMetre, "1/m",
            "free samples per metre of beam (at least one per beam)")
          .nonNegative());
    v(field("noReturnCutoff", &O::noReturnCutoff, "m",
            "free points along no-return beams up to this range; 0: none")
          .nonNegative());
    v(field("freeMargin", &O::freeMargin, "m",
            "keep free samples at least this far before the return")
          .nonNegative());
    v(field("seed", &O::seed, "", "seed of the free-point sampler"));
  }
};

inline void ScanSamplingOptions::validate() const { validateFields(*this); }

/// \brief Labelled points from scans (see ScanSamplingOptions); scan i gets scan id i.
/// Deterministic for a given seed. Throws InvalidArgument naming the scan on NaN or on
/// angles/ranges of different lengths.
LabelledPoints<2> scansToPoints(const std::vector<LaserScan>& scans,
                                const ScanSamplingOptions& options = {});

/// \brief Block hold-out: scan i is held out when floor(i / blockSize) mod every == every - 1.
bool isHeldOut(int scan, int blockSize, int every);

/// \brief Splits points by the scan they came from (isHeldOut); points without a scan train.
template <int D>
void splitByScanBlocks(const LabelledPoints<D>& all, int blockSize, int every,
                       LabelledPoints<D>& train, LabelledPoints<D>& test);

extern template struct LabelledPoints<2>;
extern template struct LabelledPoints<3>;

}  // namespace sfgmp
