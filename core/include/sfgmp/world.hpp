#pragma once
/// \file world.hpp
/// \brief Simulated worlds with known geometry (discs / spheres and axis-aligned boxes): signed
/// distance with its gradient, a seeded random generator, and Hilbert-map training data as in
/// the paper's §IV-A.

#include "sfgmp/dataset.hpp"
#include "sfgmp/path_metrics.hpp"
#include "sfgmp/option_table.hpp"
#include "sfgmp/types.hpp"

#include <cstdint>
#include <vector>

namespace sfgmp {

/// \brief A disc (D = 2) or ball (D = 3) obstacle.
template <int D>
struct Disc {
  Vec<D> centre = Vec<D>::Zero();  ///< m
  double radius = 1.0;             ///< m
};

/// \brief An axis-aligned box obstacle.
template <int D>
struct AlignedBox {
  Vec<D> centre = Vec<D>::Zero();   ///< m
  Vec<D> halfSize = Vec<D>::Ones(); ///< half edge lengths (m)
};

/// \brief A world: a bounded region, obstacles, and a start and goal in free space.
template <int D>
struct World {
  Box<D> bounds;                   ///< the region (m)
  std::vector<Disc<D>> discs;      ///< disc / ball obstacles
  std::vector<AlignedBox<D>> boxes;  ///< box obstacles
  Vec<D> start = Vec<D>::Zero();   ///< planning start (m)
  Vec<D> goal = Vec<D>::Zero();    ///< planning goal (m)

  /// \brief Signed distance to the nearest obstacle boundary (m; negative inside; +inf when
  /// there are no obstacles): the minimum of the obstacles' exact signed distances.
  double signedDistance(const Vec<D>& x) const;
  /// \brief Signed distance and its gradient (unit length almost everywhere).
  double signedDistance(const Vec<D>& x, Vec<D>& gradient) const;
  /// \brief The signed distance as a SignedDistance callable for evaluatePath (copies *this).
  SignedDistance<D> signedDistanceFunction() const;
  /// \brief Number of obstacles.
  int obstacles() const { return static_cast<int>(discs.size() + boxes.size()); }
  /// \brief Throws InvalidArgument on non-finite values, non-positive sizes or an empty box.
  void validate() const;
};

/// \brief How randomWorld places obstacles (fields: OptionTable<WorldOptions<D>>).
template <int D>
struct WorldOptions {
  Box<D> bounds = {Vec<D>::Zero(), Vec<D>::Constant(10.0)};
  int discs = 5;
  int boxes = 3;
  double minRadius = 0.5;
  double maxRadius = 1.2;
  double minHalfSize = 0.3;
  double maxHalfSize = 1.0;
  double endpointClearance = 1.0;
  double minGap = 0.8;
  double boundaryMargin = 0.5;
  Vec<D> startFraction = Vec<D>::Constant(0.1);
  Vec<D> goalFraction = Vec<D>::Constant(0.9);
  bool blockStraightLine = true;
  int maxAttempts = 10000;
  std::uint64_t seed = 0;

  /// \brief Throws InvalidArgument naming the first option out of range.
  void validate() const;
};

/// \brief The fields of WorldOptions.
template <int D>
struct OptionTable<WorldOptions<D>> {
  static constexpr const char* name = "WorldOptions";
  template <class V>
  static void visit(V&& v) {
    using O = WorldOptions<D>;
    v(field("bounds", &O::bounds, "m", "the region (lo corner; hi corner)"));
    v(field("discs", &O::discs, "", "number of disc (sphere) obstacles").nonNegative());
    v(field("boxes", &O::boxes, "", "number of box obstacles").nonNegative());
    v(field("minRadius", &O::minRadius, "m", "smallest disc radius").positive());
    v(field("maxRadius", &O::maxRadius, "m", "largest disc radius").positive());
    v(field("minHalfSize", &O::minHalfSize, "m", "smallest box half edge").positive());
    v(field("maxHalfSize", &O::maxHalfSize, "m", "largest box half edge").positive());
    v(field("endpointClearance", &O::endpointClearance, "m",
            "start and goal stay this far from every obstacle")
          .nonNegative());
    v(field("minGap", &O::minGap, "m",
            "obstacles keep at least this gap between their bounding circles / spheres, so "
            "that passages exist between them; 0 allows overlaps")
          .nonNegative());
    v(field("boundaryMargin", &O::boundaryMargin, "m", "obstacles stay this far inside the bounds")
          .nonNegative());
    v(field("startFraction", &O::startFraction, "", "start as fractions of the bounds"));
    v(field("goalFraction", &O::goalFraction, "", "goal as fractions of the bounds"));
    v(field("blockStraightLine", &O::blockStraightLine, "",
            "the first disc is centred on the start-goal segment (at a random fraction in "
            "[0.35, 0.65], offset sideways by 0.3-0.7 radii), so the straight line is blocked"));
    v(field("maxAttempts", &O::maxAttempts, "", "rejection-sampling attempts per obstacle")
          .atLeast(1));
    v(field("seed", &O::seed, "", "seeds the placement"));
  }
};

/// \brief A random world: obstacles placed uniformly (rejection-sampled so that start and goal
/// keep `endpointClearance`); deterministic for a seed. Throws std::runtime_error when an
/// obstacle cannot be placed in maxAttempts.
template <int D>
World<D> randomWorld(const WorldOptions<D>& options);

/// \brief How Hilbert-map training data is drawn from a world (§IV-A; fields:
/// OptionTable<WorldSamplingOptions>).
struct WorldSamplingOptions {
  double occupiedPerMetre = 20.0;
  double freeDensity = 8.0;
  double freeMargin = 0.05;
  std::uint64_t seed = 0;
};

/// \brief The fields of WorldSamplingOptions.
template <>
struct OptionTable<WorldSamplingOptions> {
  static constexpr const char* name = "WorldSamplingOptions";
  template <class V>
  static void visit(V&& v) {
    using O = WorldSamplingOptions;
    v(field("occupiedPerMetre", &O::occupiedPerMetre, "1/m (3D: 1/m^2)",
            "occupied points per metre of obstacle boundary")
          .nonNegative());
    v(field("freeDensity", &O::freeDensity, "1/m^2 (3D: 1/m^3)",
            "free points per unit area (volume) of the bounds")
          .nonNegative());
    v(field("freeMargin", &O::freeMargin, "m",
            "free points keep at least this distance outside obstacles")
          .nonNegative());
    v(field("seed", &O::seed, "", "seeds the sampler"));
  }
};

/// \brief Training data as in §IV-A: occupied points (label 1) uniformly on obstacle
/// boundaries (those inside another obstacle dropped), free points (label 0) uniformly in the
/// bounds with signed distance > freeMargin, none inside obstacles. scan ids are -1.
template <int D>
LabelledPoints<D> sampleTrainingData(const World<D>& world, const WorldSamplingOptions& options);

extern template struct World<2>;
extern template struct World<3>;
extern template struct WorldOptions<2>;
extern template struct WorldOptions<3>;

}  // namespace sfgmp
