#pragma once
/// \file scan_likelihood.hpp
/// \brief A sensor model for localisation on a continuous occupancy map: the log-likelihood of a
/// planar laser scan taken from a given pose.
///
/// For each used beam (every `decimation`-th return within rangeLimit; no-return beams carry no
/// evidence, as in MRPT's likelihood field) the scan's log-likelihood adds
///
///  - a likelihood-field term at the return x_e (Thrun, Burgard & Fox, Probabilistic Robotics,
///    §6.4, with the robust mixture of MRPT's COccupancyGridMap2D::lmLikelihoodField_Thrun):
///        log( zHit exp(-d(x_e)^2 / (2 sigmaHit^2)) + zRandom / randomRange ),
///    where d(x) is the distance from x to the occupied region {p > occupiedThreshold}, clipped
///    at maxDistance. The continuous map gives it without a search: with the logit
///    z = log(p / (1 - p)) and its gradient (grad z = grad p / (p (1 - p))),
///        d(x) = (z_occ - z(x)) / ||grad z(x)||,   z_occ = logit(occupiedThreshold),
///    the distance to the boundary z = z_occ along the steepest ascent of the first-order
///    model of z (exact when z is affine in the distance to a wall, as a logistic wall profile
///    is); d = 0 inside the occupied region, maxDistance where the gradient vanishes (space the
///    map knows nothing of, or far from every wall);
///  - free-space evidence along the beam: at the distances r - freeMargin - k freeStep
///    (k = 0 .. freeSamples - 1, those beyond the sensor),
///        freeWeight log( freeOutlier + (1 - freeOutlier) (1 - p(x_k)) ),
///    which a grid's likelihood field lacks: a pose whose beams cross walls of the map is
///    penalised even where its returns happen to land on other walls. freeOutlier bounds the
///    penalty of one sample, against map errors and things that moved.
///
/// With `cache`, both per-point terms are read from a lattice of step cacheResolution (by default
/// the field's resolution(), e.g. a Hilbert map's feature spacing) over the field's bounds, filled lazily (each node from one occupancy-and-gradient query) and
/// interpolated bilinearly, as MRPT's grid caches its likelihood field; the cache must be
/// cleared (clearCache) when the field changes. Queries are const and thread-safe (the cache's
/// nodes are atomics), and allocate nothing.

#include "sfgmp/dataset.hpp"
#include "sfgmp/occupancy_field.hpp"
#include "sfgmp/option_table.hpp"

#include <atomic>
#include <memory>
#include <vector>

namespace sfgmp {

/// \brief The parameters of ScanLikelihoodModel (see the file comment for the model; fields:
/// OptionTable<ScanLikelihoodOptions>).
struct ScanLikelihoodOptions {
  int decimation = 5;
  double rangeLimit = 40.0;
  double zHit = 0.95;
  double zRandom = 0.05;
  double randomRange = 81.0;
  double sigmaHit = 0.15;
  double maxDistance = 0.3;
  double occupiedThreshold = 0.9;
  double freeWeight = 0.2;
  int freeSamples = 1;
  double freeStep = 0.2;
  double freeMargin = 0.15;
  double freeOutlier = 0.05;
  bool cache = true;
  double cacheResolution = 0.0;

  /// \brief Throws InvalidArgument naming the first option out of range.
  void validate() const;
};

/// \brief The fields of ScanLikelihoodOptions (MRPT's COccupancyGridMap2D::TLikelihoodOptions
/// names in brackets).
template <>
struct OptionTable<ScanLikelihoodOptions> {
  static constexpr const char* name = "ScanLikelihoodOptions";
  template <class V>
  static void visit(V&& v) {
    using O = ScanLikelihoodOptions;
    v(field("decimation", &O::decimation, "", "use every decimation-th beam [LF_decimation]")
          .atLeast(1));
    v(field("rangeLimit", &O::rangeLimit, "m", "returns farther than this are ignored")
          .positive());
    v(field("zHit", &O::zHit, "", "weight of the hit term [LF_zHit]").inRange(0, 1));
    v(field("zRandom", &O::zRandom, "", "weight of the uniform outlier term [LF_zRandom]")
          .inLeftOpenRange(0, 1));
    v(field("randomRange", &O::randomRange, "m",
            "the outlier density is zRandom / randomRange [LF_maxRange]")
          .positive());
    v(field("sigmaHit", &O::sigmaHit, "m",
            "standard deviation of the hit term in the distance to the walls [LF_stdHit]")
          .positive());
    v(field("maxDistance", &O::maxDistance, "m",
            "distances to the occupied region are clipped here [LF_maxCorrsDistance]")
          .positive());
    v(field("occupiedThreshold", &O::occupiedThreshold, "",
            "the occupied region (the walls' core) is p > this")
          .inOpenRange(0, 1));
    v(field("freeWeight", &O::freeWeight, "", "weight of each free-space sample's term")
          .nonNegative());
    v(field("freeSamples", &O::freeSamples, "",
            "free-space samples per beam; 0: no free-space evidence")
          .nonNegative());
    v(field("freeStep", &O::freeStep, "m", "spacing of the free-space samples along a beam")
          .positive());
    v(field("freeMargin", &O::freeMargin, "m",
            "distance from the return to the nearest free-space sample")
          .nonNegative());
    v(field("freeOutlier", &O::freeOutlier, "",
            "mixture weight bounding one free-space sample's penalty")
          .inLeftOpenRange(0, 1));
    v(field("cache", &O::cache, "",
            "read the terms from a lazily filled lattice (else query each exactly) "
            "[enableLikelihoodCache]"));
    v(field("cacheResolution", &O::cacheResolution, "m",
            "lattice step of the cache; 0: the field's resolution()")
          .nonNegative());
  }
};

inline void ScanLikelihoodOptions::validate() const { validateFields(*this); }

/// \brief Beams of a scan ready for repeated evaluation at many poses (ScanLikelihoodModel::
/// prepare): the used beams' directions and ranges in the frame the scan's pose is given in.
struct PreparedScan {
  Vec<2> origin = Vec<2>::Zero();  ///< sensor position in that frame (m)
  std::vector<Vec<2>> directions;  ///< unit beam directions in that frame
  std::vector<double> ranges;      ///< ranges of the used beams (m)

  /// \brief Number of used beams.
  std::size_t size() const { return ranges.size(); }
};

/// \brief The scan likelihood on an occupancy field (see the file comment).
///
/// The model keeps a reference to the field: the field must outlive it. Construct once per map
/// (the cache is allocated here, sized by the field's bounds and checked against the memory
/// budget) and call clearCache() after the field changes.
class ScanLikelihoodModel {
 public:
  /// \brief The model on `field`; throws InvalidArgument on bad options, ResourceLimit when
  /// the cache would exceed the memory budget.
  explicit ScanLikelihoodModel(const OccupancyField<2>& field,
                               const ScanLikelihoodOptions& options = {});
  ~ScanLikelihoodModel();
  ScanLikelihoodModel(const ScanLikelihoodModel&) = delete;
  ScanLikelihoodModel& operator=(const ScanLikelihoodModel&) = delete;

  /// \brief The options.
  const ScanLikelihoodOptions& options() const { return options_; }

  /// \brief The used beams of `scan` (its pose taken in some frame F: the robot's, for a scan
  /// whose x, y, theta is the sensor's mounting; the world's, for a scan seen from the world).
  /// Throws InvalidArgument on angles and ranges of different lengths or a non-finite pose.
  PreparedScan prepare(const LaserScan& scan) const;

  /// \brief log p(scan | pose): the scan prepared in frame F, F placed at `pose` = (x, y, theta)
  /// in the field's frame.
  double logLikelihood(const PreparedScan& scan, const Vec<3>& pose) const;

  /// \brief log p(scan) for a scan whose pose is given in the field's frame.
  double logLikelihood(const LaserScan& scan) const;

  /// \brief The likelihood-field term of a return at x (log).
  double hitTerm(const Vec<2>& x) const;
  /// \brief The free-space term of a sample at x (log, before freeWeight).
  double freeTerm(const Vec<2>& x) const;
  /// \brief d(x): the distance to the occupied region (see the file comment), in [0, maxDistance].
  double distanceToOccupied(const Vec<2>& x) const;

  /// \brief Forgets every cached term (call after the field has changed).
  void clearCache();

 private:
  struct Cache;
  // d from the occupancy p at a point and its gradient.
  double distanceFrom(double p, const Vec<2>& gradient) const;
  // The free-space term of occupancy p.
  double freeOf(double p) const;
  // The hit term at x straight from the field.
  double exactHit(const Vec<2>& x) const;
  double cachedTerm(const Vec<2>& x, bool hit) const;

  const OccupancyField<2>& field_;
  ScanLikelihoodOptions options_;
  double logitOccupied_ = 0;
  std::unique_ptr<Cache> cache_;
};

}  // namespace sfgmp
