#pragma once
/// \file global_planner.hpp
/// \brief The global stage: a deterministic search on a lattice of the occupancy field that
/// picks the corridor(s) SFGMP refines, the k best of them in distinct homotopy classes.
///
/// Lattice (built once per field revision, lazily, and shared; see GlobalPlanner). Nodes on a
/// regular grid of spacing h over field.bounds(). A node x is valid when every point of the
/// robot's footprint is below P_valid: max_u p(x + u) < validThreshold over the body points u
/// (rounded to lattice offsets) and, with footprintRadius r > 0, no node with p >= P_valid lies
/// within r of x (an exact Euclidean distance transform of the lattice). Moves go to the 8 (2D)
/// or 26 (3D) neighbours without cutting corners (every node of the unit cell between the two
/// ends is valid).
///
/// Cost. A move of length ds costs ds (1 + w c(x)) (trapezoid rule over its ends), c the mean
/// occupancy over the body points, so a path costs L + w int c ds. SFGMP's objective (Eq. (4),
/// lambda normalised by the squared initial length L0^2) is U = 1/L int c ds + lambda/2 (L/L0)^2
/// for a path at constant speed; L0 U, linearised in L around L0, is int c ds + lambda L + const,
/// so w = 1 / lambda ranks corridors as SFGMP's objective does (w = 4 for lambda = 0.25).
///
/// Search: A* (heuristic: the Euclidean distance, admissible as every move costs at least its
/// length) from the valid nodes near the start to those near the goal (each joined by a straight
/// segment that is free on the field). "No path" is known before any search: the valid nodes are
/// labelled by connected component when the lattice is built.
///
/// Homotopy classes (2D). Obstacles are the connected components (8-connected) of invalid
/// nodes; those touching the lattice border merge with the outside. Each remaining one (an
/// island) whose bounding box has a diagonal of at least minObstacleSize gets a ray from one of
/// its nodes upward (+y) to the border; rays of islands in one lattice column are offset by
/// distinct infinitesimals, so no two rays meet. A path's word is the sequence of its signed ray
/// crossings (+i left to right, -i right to left), freely reduced; two paths between the same
/// ends are homotopic in the plane minus those islands exactly when their reduced words are
/// equal (the crossing word is the path's element of the fundamental group, a free group with
/// one generator per island). The search runs on (node, word) pairs (Bhattacharya, Likhachev &
/// Kumar, "Topological constraints in search-based robot path planning", Auton. Robots 2012), so
/// the goal is reached once per class in order of cost: the first k classes are the k best.
/// Islands smaller than minObstacleSize still block moves but do not separate classes: passing
/// one on either side changes the cost by about its size, and SFGMP's refinement would return
/// nearly the same path.
///
/// Homotopy classes (3D). A path can pass a ball on any side and stay homotopic, so 3D classes
/// come only from handles (a ring, a window in a wall), which rays cannot capture. In 3D the
/// alternatives come from repeated searches in which the cost near every corridor found so far
/// is raised (by 1 + w per metre within `alternativeRadius`); a new corridor is kept when it is
/// not deformable into an earlier one by the straight-line homotopy (points at equal arc-length
/// fraction joined by segments that stay on valid lattice cells) — a sufficient test for
/// homotopy, so two kept corridors are never straight-line deformations of each other, though
/// they may still be homotopic by a longer deformation.
///
/// Corridors are simplified before they are returned: a run of lattice moves is replaced by the
/// straight segment between its ends when the segment stays on valid lattice cells, costs no more
/// and (2D) has the same word.

#include "sfgmp/occupancy_field.hpp"
#include "sfgmp/option_table.hpp"
#include "sfgmp/planner_status.hpp"

#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace sfgmp {

/// \brief Everything that configures the global stage (the lattice and its queries); every
/// field's meaning, unit and range is in OptionTable<GlobalPlannerOptions> below.
struct GlobalPlannerOptions {
  double cellSize = 0.0;
  double validThreshold = 0.5;
  double footprintRadius = 0.0;
  double occupancyWeight = -1.0;
  int corridors = 3;
  double corridorSlack = 0.1;
  double minObstacleSize = 1.0;
  double alternativeRadius = 0.0;
  std::int64_t maxNodes = 0;
  std::int64_t maxExpansions = 0;

  /// \brief Throws InvalidArgument naming the first option out of range.
  void validate() const;
  /// \brief maxNodes, or its automatic value in dim (2 or 3) dimensions when it is 0.
  std::int64_t resolvedMaxNodes(int dim) const;
};

/// \brief The fields of GlobalPlannerOptions: meaning, unit and range.
template <>
struct OptionTable<GlobalPlannerOptions> {
  static constexpr const char* name = "GlobalPlannerOptions";
  template <class V>
  static void visit(V&& v) {
    using O = GlobalPlannerOptions;
    v(field("cellSize", &O::cellSize, "m",
            "lattice spacing h; 0: half the field's resolution, so that a wall as thin as the "
            "field's length scale still covers a node; raised when the lattice would exceed "
            "maxNodes")
          .nonNegative());
    v(field("validThreshold", &O::validThreshold, "",
            "P_valid: a node is valid when its footprint's occupancy is below this")
          .inLeftOpenRange(0, 1));
    v(field("footprintRadius", &O::footprintRadius, "m",
            "radius of a disc (2D) / ball (3D) robot: no node with p >= P_valid within it; 0: "
            "the footprint is the body points alone")
          .nonNegative());
    v(field("occupancyWeight", &O::occupancyWeight, "1/occupancy",
            "w of the move cost ds (1 + w c); negative: 1 / lambda of the SFGMP options served, "
            "and 4 (1 / SFGMP's default lambda) when the global planner is used alone"));
    v(field("corridors", &O::corridors, "",
            "k: corridors returned, in distinct homotopy classes")
          .atLeast(1));
    v(field("corridorSlack", &O::corridorSlack, "",
            "alternatives costing more than (1 + corridorSlack) x the best corridor are not "
            "returned (refinement shortens a simplified corridor by a few per cent at most)")
          .nonNegative());
    v(field("minObstacleSize", &O::minObstacleSize, "m",
            "2D: islands whose bounding-box diagonal is below this do not separate classes")
          .nonNegative());
    v(field("alternativeRadius", &O::alternativeRadius, "m",
            "3D alternatives: the cost is raised within this distance of earlier corridors; "
            "0: 1 m")
          .nonNegative());
    v(field("maxNodes", &O::maxNodes, "",
            "upper bound on lattice nodes (0, or at least 16); a finer cellSize is coarsened to "
            "fit (about 13 B per node); 0: 2^25 in 2D, 2^22 in 3D, where a query's cost grows "
            "with the cube of 1 / cellSize (geb079, 41 x 17 x 5 m at 0.1 m resolution: 27.6 M "
            "nodes at half the resolution, a one-minute query; 3.5 M at the resolution)")
          .inRange(0, 2147483647.0));
    v(field("maxExpansions", &O::maxExpansions, "",
            "upper bound on search states expanded per query (the search ends with the "
            "corridors found so far); 0: 8 x the lattice's nodes")
          .nonNegative());
  }
};

/// \brief One corridor: a collision-free (on the lattice) polyline from start to goal.
template <int D>
struct Corridor {
  PointSet<D> path;       ///< simplified polyline, first row the start, last row the goal (m)
  double cost = 0;        ///< int (1 + w c) ds along `path` (bilinear c on the lattice) (m)
  double length = 0;      ///< polyline length (m)
  double latticeCost = 0; ///< cost of the lattice path before simplification (m)
  /// 2D: the reduced crossing word (+-(i + 1) for island i; see the file comment); empty for
  /// the class of paths that cross no ray, and always empty in 3D.
  std::vector<int> word;
};

/// \brief What GlobalPlanner::plan returns.
template <int D>
struct GlobalPlan {
  /// ExactSolution with at least one corridor; NoSolution when none exists at the lattice's
  /// resolution (`message` says why); InvalidStart / InvalidGoal when p(start) / p(goal) >=
  /// P_valid.
  PlannerStatus status = PlannerStatus::NoSolution;
  std::vector<Corridor<D>> corridors;  ///< best (lowest cost) first, distinct classes
  double seconds = 0;        ///< query time (s), the lattice build excluded
  double buildSeconds = 0;   ///< time of the lattice (re)build this query waited for (s); 0: reused
  std::int64_t expansions = 0;  ///< search states expanded
  std::string message;       ///< why there is no corridor (empty otherwise)
};

/// \brief Build figures of one lattice.
struct LatticeInfo {
  double cellSize = 0;         ///< h actually used (m)
  std::int64_t nodes = 0;      ///< lattice nodes
  std::int64_t validNodes = 0; ///< nodes whose footprint is free
  int components = 0;          ///< connected components of valid nodes
  int islands = 0;             ///< 2D: obstacles that separate homotopy classes (rays)
  double buildSeconds = 0;     ///< wall time of the build (s)
  std::size_t bytes = 0;       ///< memory held by the lattice (B)
  std::uint64_t revision = 0;  ///< the field revision it was built from
};

namespace detail {
template <int D>
class Lattice;
}

/// \brief The global stage on an occupancy field (multi-query).
///
/// The lattice is built on the first query and kept for later ones as long as the field's
/// revision() is unchanged; a query on a changed field (HilbertMap training bumps the revision)
/// rebuilds it, unless refresh() brought it up to date for a known changed region. Lattices are
/// also kept in a small process-wide cache (the 4 most recently used, keyed by field revision,
/// spacing, threshold and footprint), so planners created per query (sfgmp.plan in Python, one
/// SfgmpPlanner per comparison run, the MRPT planner) share one build per map. Queries are
/// thread-safe; the field must outlive the planner's queries.
template <int D>
class GlobalPlanner {
 public:
  /// \brief A global planner for a robot with these body points (offsets from the reference
  /// point, m; default a point robot). Throws InvalidArgument on bad options.
  explicit GlobalPlanner(const GlobalPlannerOptions& options = {},
                         std::vector<Vec<D>> bodyPoints = {Vec<D>::Zero()});

  /// \brief Up to options.corridors corridors from start to goal on `field` (building or
  /// reusing the lattice). `occupancyWeight` >= 0 overrides the options' w for this query.
  /// Throws InvalidArgument when start or goal is not finite or outside field.bounds().
  GlobalPlan<D> plan(const OccupancyField<D>& field, const Vec<D>& start, const Vec<D>& goal,
                     double occupancyWeight = -1.0) const;

  /// \brief Builds (or fetches from the cache) the lattice for the field's current revision;
  /// returns its figures. plan() does this on demand.
  LatticeInfo build(const OccupancyField<D>& field) const;

  /// \brief Brings the lattice up to date with the field's current revision by re-querying only
  /// the nodes within `changed` (plus the footprint), the field being unchanged elsewhere (e.g.
  /// new scans inserted into a Hilbert map with sparse features, whose weights change only near
  /// the new points). Without a lattice it builds one. Returns its figures.
  LatticeInfo refresh(const OccupancyField<D>& field, const Box<D>& changed) const;

  /// \brief Figures of the current lattice (zeros before the first build).
  LatticeInfo info() const;
  /// \brief The options.
  const GlobalPlannerOptions& options() const { return options_; }
  /// \brief The body points.
  const std::vector<Vec<D>>& bodyPoints() const { return bodyPoints_; }

  /// \brief Empties the process-wide lattice cache (lattices held by planners stay alive).
  static void clearCache();

  /// \brief The reduced crossing word of a polyline on the current lattice (2D; empty in 3D or
  /// before any build): how tests and callers check that two paths are in distinct classes.
  std::vector<int> homotopyWord(const PointSet<D>& polyline) const;

 private:
  std::shared_ptr<const detail::Lattice<D>> latticeFor(const OccupancyField<D>& field,
                                                       double* waitedSeconds) const;

  GlobalPlannerOptions options_;
  std::vector<Vec<D>> bodyPoints_;
  mutable std::mutex mutex_;
  mutable std::shared_ptr<const detail::Lattice<D>> lattice_;
};

extern template class GlobalPlanner<2>;
extern template class GlobalPlanner<3>;

}  // namespace sfgmp
