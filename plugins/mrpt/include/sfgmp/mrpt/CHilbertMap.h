#pragma once
/// \file CHilbertMap.h
/// \brief sfgmp::mrpt::CHilbertMap: a Hilbert map (Ramos & Ott 2015; the SFGMP paper's §III-A)
/// as an MRPT metric map.

#include "sfgmp/hilbert_map.hpp"
#include "sfgmp/mrpt/mrpt_namespace.hpp"
#include "sfgmp/occupied_boundary.hpp"
#include "sfgmp/scan_likelihood.hpp"

#include <mrpt/config/CLoadableOptions.h>
#include <mrpt/img/CImage.h>
#include <mrpt/maps/CMetricMap.h>
#include <mrpt/maps/CSimplePointsMap.h>
#include <mrpt/obs/obs_frwds.h>

#include <cstdint>
#include <iosfwd>
#include <memory>
#include <mutex>
#include <string>

namespace sfgmp::mrpt {

/// \brief A continuous occupancy map p(x) = sigma(w^T phi(x)) (sfgmp::HilbertMap<2>) behind
/// MRPT's mrpt::maps::CMetricMap interface.
///
/// - Inserting a CObservation2DRangeScan turns it into labelled points (sfgmp::scansToPoints:
///   an occupied point per return, free points sampled along each beam) and runs SGD on them
///   (HilbertMap::train, one pass by default, i.e. HilbertMap::partialFit). Other observation
///   types are not inserted (insertObservation returns false).
/// - The likelihood of a 2D scan is sfgmp::ScanLikelihoodModel's (a likelihood field from the
///   occupancy and its gradient at the returns, free-space evidence along the beams, MRPT's
///   robust mixture against outliers; likelihoodOptions, a ScanLikelihoodOptions), its terms
///   cached over the map as COccupancyGridMap2D caches its likelihood field, the cache dropped
///   whenever the map or the options change. The beams of the last observation are kept while
///   the same object is evaluated at many poses (a particle filter's update); as with MRPT's own
///   per-observation caches, an observation changed in place is new when its ranges, geometry or
///   timestamp change (its validity flags alone are not looked at). Other observations have
///   none.
/// - getAsSimplePointsMap is the occupied region's boundary as points (sfgmp::occupiedBoundary:
///   where p crosses the occupied threshold next to known free space), built when first asked
///   for and kept while the map stays the same; determineMatching2D, compute3DMatchingRatio and
///   squareDistanceToClosestCorrespondence are those of that points map (MRPT's own: stable
///   indices into it, onlyUniqueRobust, mean squared distance), so scan matchers such as
///   mrpt::slam::CICP match against it; determineMatching3D is not supported (MRPT's base class
///   throws).
/// - getVisualizationInto draws a textured plane; the texture is computed once per map and
///   render options, as a grid map's cells are drawn once.
/// - Created from `.ini` files as `sfgmp::mrpt::CHilbertMap` or `hilbertMap` (see TMapDefinition),
///   serialised in MRPT archives (as the bytes of its .hmap file, sfgmp::io::encodeMap, plus the
///   plugin's options), and registered for deserialisation when the library is loaded
///   (link it, or `mrpt::system::loadPluginModule("libsfgmp_mrpt.so")`).
///
/// The wrapped map is an sfgmp::OccupancyField<2> (occupancyField()), so every sfgmp planner
/// runs on it directly.
class CHilbertMap : public mrpt::maps::CMetricMap {
  DEFINE_SERIALIZABLE(CHilbertMap, sfgmp::mrpt)

 public:
  /// \brief How an inserted scan becomes training data (the ScanSamplingOptions it derives
  /// from; scan k is sampled with seed + k) and how long it is trained on. Fields:
  /// OptionTable<CHilbertMap::TInsertionOptions>.
  class TInsertionOptions : public mrpt::config::CLoadableOptions, public ScanSamplingOptions {
   public:
    /// \brief Reads the fields present in `section` (names as the members); throws
    /// InvalidArgument naming section, key and value on a malformed or out-of-range value.
    void loadFromConfigFile(const mrpt::config::CConfigFileBase& source,
                            const std::string& section) override;
    /// \brief Writes every field to `section`.
    void saveToConfigFile(mrpt::config::CConfigFileBase& target,
                          const std::string& section) const override;
    /// \brief Prints every field.
    void dumpToTextStream(std::ostream& out) const override;
    /// \brief Throws InvalidArgument naming the first field out of range.
    void validate() const;
    /// \brief The sampling options for the k-th inserted scan (seed + k).
    ScanSamplingOptions sampling(std::int64_t k) const;

    int passes = 1;
    double horizontalTolerance = 0.01;
  };
  /// \brief Options used by insertObservation.
  TInsertionOptions insertionOptions;

  /// \brief Options of the observation likelihood (the sfgmp::ScanLikelihoodOptions it derives
  /// from, the keys of MRPT's grid likelihood options where there is one) and of the matching
  /// functions. Fields: OptionTable<CHilbertMap::TLikelihoodOptions>.
  class TLikelihoodOptions : public mrpt::config::CLoadableOptions, public ScanLikelihoodOptions {
   public:
    /// \brief Reads the fields present in `section`; throws InvalidArgument on bad values.
    void loadFromConfigFile(const mrpt::config::CConfigFileBase& source,
                            const std::string& section) override;
    /// \brief Writes every field to `section`.
    void saveToConfigFile(mrpt::config::CConfigFileBase& target,
                          const std::string& section) const override;
    /// \brief Prints every field.
    void dumpToTextStream(std::ostream& out) const override;
    /// \brief Throws InvalidArgument naming the first field out of range.
    void validate() const;
    /// \brief The sensor model's options (this, as the base).
    const ScanLikelihoodOptions& model() const { return *this; }

    BoundaryOptions boundary;
    double searchRadius = 0.5;
  };
  /// \brief Options used by computeObservationLikelihood and the matching functions.
  TLikelihoodOptions likelihoodOptions;

  /// \brief How the map is drawn (getVisualizationInto, saveMetricMapRepresentationToFile).
  /// Fields: OptionTable<CHilbertMap::TRenderOptions>.
  class TRenderOptions : public mrpt::config::CLoadableOptions {
   public:
    /// \brief Reads the fields present in `section`; throws InvalidArgument on bad values.
    void loadFromConfigFile(const mrpt::config::CConfigFileBase& source,
                            const std::string& section) override;
    /// \brief Writes every field to `section`.
    void saveToConfigFile(mrpt::config::CConfigFileBase& target,
                          const std::string& section) const override;
    /// \brief Prints every field.
    void dumpToTextStream(std::ostream& out) const override;
    /// \brief Throws InvalidArgument naming the first field out of range.
    void validate() const;

    double pixelSize = 0.05;
    int maxPixels = 4096;
  };
  /// \brief Options used when drawing the map.
  TRenderOptions renderOptions;

  /// \brief Default options on the extent [-10, 10] x [-10, 10] m.
  CHilbertMap();
  /// \brief An untrained map with `options`, covering `extent` (m). Sparse features are placed
  /// on the grid over the extent; Nystrom inducing points on a regular grid over it (k-means
  /// needs data: wrap a fitted map instead); Fourier features are drawn with options.seed.
  CHilbertMap(const HilbertMapOptions& options, const Box<2>& extent);
  /// \brief Wraps an existing (e.g. fitted, or loaded with sfgmp::io::loadMapAs<2>) map.
  explicit CHilbertMap(HilbertMap<2> map);

  /// \brief The wrapped map.
  const HilbertMap<2>& hilbertMap() const { return map_; }
  /// \brief Replaces the wrapped map (the count of inserted scans restarts at 0).
  void setHilbertMap(HilbertMap<2> map);
  /// \brief The map as the field every sfgmp planner consumes.
  const OccupancyField<2>& occupancyField() const { return map_; }
  /// \brief p(x, y) (Eq. (2)).
  double occupancy(double x, double y) const;
  /// \brief Scans inserted since construction or the last clear().
  std::int64_t insertedScans() const { return insertedScans_; }

  /// \brief True while every weight is zero (p = 0.5 everywhere): nothing learnt.
  bool isEmpty() const override;
  /// \brief Writes `prefix`.png (the occupancy raster over the map's bounds, viridis) and
  /// `prefix`.hmap (the map, sfgmp::io::saveMap: what `sfgmp plan` / `eval` read), both atomically.
  void saveMetricMapRepresentationToFile(const std::string& prefix) const override;
  /// \brief Adds a textured plane (grey levels 1 - p, like MRPT's grid maps) over the bounds;
  /// nothing when genericMapParams.enableSaveAs3DObject is false.
  void getVisualizationInto(mrpt::opengl::CSetOfObjects& o) const override;
  /// \brief One line: features, extent, training so far.
  std::string asString() const override;

  /// \brief The occupied region's boundary as points (see the class comment); owned by the map,
  /// valid until the map or likelihoodOptions.boundary changes. Never null (empty when the map
  /// has learnt nothing).
  const mrpt::maps::CSimplePointsMap* getAsSimplePointsMap() const override;
  using mrpt::maps::CMetricMap::getAsSimplePointsMap;

  /// \brief getAsSimplePointsMap()->determineMatching2D(...): each point of `otherMap` (placed at
  /// `otherMapPose`) paired with the nearest boundary point within the correspondence distance;
  /// globalIdx is that point's index in getAsSimplePointsMap().
  void determineMatching2D(const mrpt::maps::CMetricMap* otherMap,
                           const mrpt::poses::CPose2D& otherMapPose,
                           mrpt::tfest::TMatchingPairList& correspondences,
                           const mrpt::maps::TMatchingParams& params,
                           mrpt::maps::TMatchingExtraResults& extraResults) const override;
  /// \brief getAsSimplePointsMap()->compute3DMatchingRatio(...).
  float compute3DMatchingRatio(const mrpt::maps::CMetricMap* otherMap,
                               const mrpt::poses::CPose3D& otherMapPose,
                               const mrpt::maps::TMatchingRatioParams& params) const override;
  /// \brief Squared distance from (x0, y0) to the nearest boundary point, at most
  /// likelihoodOptions.searchRadius^2.
  float squareDistanceToClosestCorrespondence(float x0, float y0) const override;

  MAP_DEFINITION_START(CHilbertMap)
  /// Extent covered by the map (m): the sparse feature grid needs it before data arrives.
  double min_x = -10.0, max_x = 10.0, min_y = -10.0, max_y = 10.0;
  /// Features and SGD (section `<prefix>_creationOpts`, keys named as the fields; `features`
  /// and `centres` take the names sparse/fourier/nystrom and kmeans/grid). A `features` key
  /// naming another kind first resets the fields to HilbertMapOptions::defaultsFor(that kind).
  sfgmp::HilbertMapOptions hilbertOptions;
  /// Section `<prefix>_insertOpts`.
  sfgmp::mrpt::CHilbertMap::TInsertionOptions insertionOpts;
  /// Section `<prefix>_likelihoodOpts`.
  sfgmp::mrpt::CHilbertMap::TLikelihoodOptions likelihoodOpts;
  /// Section `<prefix>_renderOpts`.
  sfgmp::mrpt::CHilbertMap::TRenderOptions renderOpts;
  MAP_DEFINITION_END(CHilbertMap)

 private:
  void internal_clear() override;
  bool internal_insertObservation(
      const mrpt::obs::CObservation& obs,
      const std::optional<const mrpt::poses::CPose3D>& robotPose = std::nullopt) override;
  double internal_computeObservationLikelihood(
      const mrpt::obs::CObservation& obs, const mrpt::poses::CPose3D& takenFrom) const override;
  bool internal_canComputeObservationLikelihood(
      const mrpt::obs::CObservation& obs) const override;

  // Called whenever map_ changes: drops what was computed from it.
  void mapChanged();

  // What is computed from the map when first needed and kept while the map (and the options it
  // was computed with) stay the same; a copy of the map starts with none of it.
  struct Derived {
    Derived() = default;
    Derived(const Derived&) {}
    Derived& operator=(const Derived&) { return *this; }
    std::mutex mutex;
    std::shared_ptr<const ScanLikelihoodModel> model;  // for the current map and options
    std::uint64_t scanKey = 0;                         // the last observation prepared ...
    std::shared_ptr<const PreparedScan> scan;          // ... in the robot's frame
    std::shared_ptr<mrpt::maps::CSimplePointsMap> boundary;  // getAsSimplePointsMap
    // The same points for 3D queries only: MRPT 2.5's points maps throw "There are no points in
    // the KD-tree" on a 3D query once a 2D query has built their 2D tree.
    std::shared_ptr<mrpt::maps::CSimplePointsMap> boundary3d;
    BoundaryOptions boundaryOptions;                   // ... computed with these
    std::shared_ptr<mrpt::img::CImage> texture;        // getVisualizationInto
    double texturePixel = 0;                           // ... texel size (m)
  };
  std::shared_ptr<const ScanLikelihoodModel> likelihoodModel() const;
  std::shared_ptr<const ScanLikelihoodModel> modelLocked() const;  // derived_.mutex held
  const mrpt::maps::CSimplePointsMap& boundaryPoints(bool for3d = false) const;

  HilbertMap<2> map_;
  std::int64_t insertedScans_ = 0;
  mutable Derived derived_;
};

}  // namespace sfgmp::mrpt

namespace sfgmp {

/// \brief The fields of CHilbertMap::TInsertionOptions (`insertOpts` in the .ini): the scan
/// sampling of ScanSamplingOptions, then the training.
template <>
struct OptionTable<mrpt::CHilbertMap::TInsertionOptions> {
  static constexpr const char* name = "CHilbertMap::TInsertionOptions";
  template <class V>
  static void visit(V&& v) {
    using O = mrpt::CHilbertMap::TInsertionOptions;
    OptionTable<ScanSamplingOptions>::visit(v);
    v(field("passes", &O::passes, "", "SGD passes over each scan's points").atLeast(1));
    v(field("horizontalTolerance", &O::horizontalTolerance, "rad",
            "scans tilted more than this from the horizontal plane are ignored")
          .inRightOpenRange(0, 1.5707963267948966));
  }
};

/// \brief The fields of CHilbertMap::TLikelihoodOptions (`likelihoodOpts` in the .ini): the
/// sensor model's, then the boundary points' (keys boundary.step, ...) and the matching radius.
template <>
struct OptionTable<mrpt::CHilbertMap::TLikelihoodOptions> {
  static constexpr const char* name = "CHilbertMap::TLikelihoodOptions";
  template <class V>
  static void visit(V&& v) {
    using O = mrpt::CHilbertMap::TLikelihoodOptions;
    OptionTable<ScanLikelihoodOptions>::visit(v);
    v(field("boundary", &O::boundary, "",
            "the occupied boundary of getAsSimplePointsMap and the matching functions"));
    v(field("searchRadius", &O::searchRadius, "m",
            "squareDistanceToClosestCorrespondence gives at most its square")
          .positive());
  }
};

/// \brief The fields of CHilbertMap::TRenderOptions (`renderOpts` in the .ini).
template <>
struct OptionTable<mrpt::CHilbertMap::TRenderOptions> {
  static constexpr const char* name = "CHilbertMap::TRenderOptions";
  template <class V>
  static void visit(V&& v) {
    using O = mrpt::CHilbertMap::TRenderOptions;
    v(field("pixelSize", &O::pixelSize, "m", "metres per pixel / texel").positive());
    v(field("maxPixels", &O::maxPixels, "",
            "larger images are drawn with coarser pixels (pixels per side)")
          .atLeast(16));
  }
};

}  // namespace sfgmp

