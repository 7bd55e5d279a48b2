#pragma once
/// \file hilbert_map.hpp
/// \brief Hilbert maps: continuous occupancy by logistic regression on approximate kernel
/// features (Ramos & Ott, "Hilbert maps: scalable continuous occupancy mapping with stochastic
/// gradient descent", RSS 2015; the SFGMP paper's §III-A).

#include "sfgmp/dataset.hpp"
#include "sfgmp/features.hpp"
#include "sfgmp/occupancy_field.hpp"
#include "sfgmp/sgd_schedule.hpp"
#include "sfgmp/option_table.hpp"

#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

namespace sfgmp {

/// \brief Everything that defines how a Hilbert map is built and trained.
///
/// Objective (per observation, y in {0, 1}, z = w^T phi(x)):
///   l(w) = log(1 + exp(z)) - y z + l2 / 2 ||w||^2 + l1 ||w||_1,
/// minimised by SGD over observations in a seeded random order. Step size at step t (counted over
/// all observations seen, across epochs and partial fits):
///   eta_t = learningRate / (1 + t / decaySteps)^decayPower.
/// The regularisers are applied lazily to the coordinates a step touches (exactly for L2, by the
/// cumulative-penalty method of Tsuruoka et al. 2009 for L1), so a sparse step costs O(active
/// features), not O(M): L2 by keeping w = s u with one scale s for all weights.
///
/// Sparse features train on all cores: each epoch follows the space-partitioned order of
/// SgdSchedule, whose phases update disjoint weights, so the map is exactly the serial SGD over
/// that order and the same for any number of threads. Every field's meaning, unit and range:
/// OptionTable<HilbertMapOptions>.
struct HilbertMapOptions {
  FeatureKind features = FeatureKind::Sparse;
  double gamma = 60.0;
  double spacing = 0.1;
  double cutoff = 1e-3;
  int components = 1000;
  NystromCentres centres = NystromCentres::KMeans;
  double margin = 1.0;
  double l2 = 1e-6;
  double l1 = 0.0;
  double learningRate = 0.5;
  double decaySteps = 2.0e5;
  double decayPower = 1.0;
  int epochs = 2;
  std::uint64_t seed = 0;
  int threads = 0;

  /// \brief Throws InvalidArgument naming the first option out of range.
  void validate() const;

  /// \brief Defaults for each feature kind. Sparse features use the values above, except on data
  /// sampled on a grid coarser than the default spacing (dataResolution, e.g. an OctoMap's leaf
  /// size): features finer than the data's own sampling cannot be told apart by them, so the
  /// lattice takes the data's resolution, spacing = max(0.1 m, dataResolution), and the kernel
  /// keeps its width in lattice units, gamma = 0.6 / spacing^2 (60 / m^2 at 0.1 m). The global
  /// approximations (Fourier, Nystrom) need a wider kernel (gamma = 2 / m^2) and use 1000
  /// (Fourier) or 300 (Nystrom) components; their features are dense with ||phi(x)|| <= ~1 (a
  /// step changes the logit by at most eta / 4), so they take larger steps for longer
  /// (learningRate 5, decaySteps 3e4, 5 epochs), and Nystrom's inducing points are chosen with
  /// the labels (NystromCentres::Supervised; scikit-learn's Nystroem takes a uniform sample,
  /// NystromCentres::Random).
  static HilbertMapOptions defaultsFor(FeatureKind kind, double dataResolution = 0);
  /// \brief The options of a fit whose caller set only the fields named in `given` (leaf paths
  /// of the option table, e.g. from command-line flags or keywords) to their values in `values`:
  /// defaultsFor(values.features, dataResolution) with those fields copied, and a sparse spacing
  /// given without gamma takes defaultGammaFor(spacing) (the kernel keeps its width in lattice
  /// units). What `sfgmp fit` and sfgmp.fit_map use. Throws InvalidArgument naming a path that
  /// is not a field.
  static HilbertMapOptions withGiven(const HilbertMapOptions& values,
                                     const std::vector<std::string>& given,
                                     double dataResolution = 0);
  /// \brief The RBF parameter the defaults pair with a sparse lattice spacing: 0.6 / spacing^2.
  static double defaultGammaFor(double spacing);
};

/// \brief The fields of HilbertMapOptions: meaning, unit and range.
template <>
struct OptionTable<HilbertMapOptions> {
  static constexpr const char* name = "HilbertMapOptions";
  template <class V>
  static void visit(V&& v) {
    using O = HilbertMapOptions;
    v(field("features", &O::features, "", "kernel approximation: sparse, fourier or nystrom"));
    v(field("gamma", &O::gamma, "1/m^2", "RBF kernel exp(-gamma ||x - x'||^2)").positive());
    v(field("spacing", &O::spacing, "m", "sparse: grid spacing of the feature centres")
          .positive());
    v(field("cutoff", &O::cutoff, "", "sparse: kernel values below this are zero")
          .inOpenRange(0, 1));
    v(field("components", &O::components, "", "Fourier / Nystrom: number of features M")
          .atLeast(1));
    v(field("centres", &O::centres, "", "Nystrom: how inducing points are picked (kmeans, grid, random, greedy, supervised)"));
    v(field("margin", &O::margin, "m", "sparse: the grid extends this far beyond the data")
          .nonNegative());
    v(field("l2", &O::l2, "", "L2 weight per observation").nonNegative());
    v(field("l1", &O::l1, "", "L1 weight per observation").nonNegative());
    v(field("learningRate", &O::learningRate, "", "SGD step size eta_0").positive());
    v(field("decaySteps", &O::decaySteps, "",
            "steps over which eta halves: eta_t = eta_0 / (1 + t / decaySteps)^decayPower")
          .positive());
    v(field("decayPower", &O::decayPower, "", "exponent of the step-size decay").nonNegative());
    v(field("epochs", &O::epochs, "", "passes over the data in fit()").nonNegative());
    v(field("seed", &O::seed, "", "seeds the features and the order of SGD steps"));
    v(field("threads", &O::threads, "",
            "sparse: training threads, 0 = all cores (the map is the same for any number; not "
            "stored in map files)")
          .nonNegative());
  }
};

/// \brief Called with (fraction done in [0, 1], a short message) during long work.
using ProgressCallback = std::function<void(double, const char*)>;

/// \brief A continuous occupancy map p(x) = sigma(w^T phi(x)) (Eq. (2)).
///
/// Thread safety: the const members (occupancy, occupancyBatch, logit, objective, weights, ...)
/// may run concurrently with each other from any number of threads; they allocate nothing shared.
/// fit() is a static function and may run concurrently with anything. train(), partialFit(),
/// setWeights(), setSteps() and assignment modify the map (train() runs its own threads inside):
/// nothing else may use the same map while one of them runs.
///
/// Sparse features grow with the data: train() and partialFit() allocate the feature blocks that
/// their observations reach (features().size() and weights().size() grow; existing weights keep
/// their indices), after checking the memory budget (ResourceLimit when it would be exceeded).
template <int D>
class HilbertMap : public OccupancyField<D> {
 public:
  using Point = Vec<D>;

  /// \brief An untrained map (w = 0, p = 0.5 everywhere) on the given features.
  HilbertMap(std::unique_ptr<FeatureMap<D>> features, const HilbertMapOptions& options,
             const Box<D>& bounds);
  HilbertMap(const HilbertMap& other);
  HilbertMap& operator=(const HilbertMap& other);
  HilbertMap(HilbertMap&&) noexcept = default;
  HilbertMap& operator=(HilbertMap&&) noexcept = default;

  /// \brief Upper bound of the bytes a map holds per feature: its weight, the L1 record of the
  /// lazy regulariser and (Nystrom) a query weight.
  static constexpr double kBytesPerFeature = 3 * sizeof(double);

  /// \brief Checks (sfgmp::checkMemory) that what `options` fix before seeing data fits the
  /// memory budget: the Fourier / Nystrom features over `bounds`, the map's weights and the
  /// training scratch; throws ResourceLimit naming the option (components), the memory it would
  /// need and the budget. Sparse features take memory where data are, not over `bounds`: their
  /// blocks are checked as they are allocated (makeFeatures, train, partialFit).
  static void checkMemoryFor(const HilbertMapOptions& options, const Box<D>& bounds);

  /// \brief The features `options` describe for data spread like `points`: sparse features on
  /// the lattice with a node at the points' lower corner minus the margin, with the blocks the
  /// points reach allocated (a ResourceLimit naming option spacing when they would exceed the
  /// memory budget); Nystrom centres come from the points (and, for supervised centres, from
  /// their `labels`, which the other kinds ignore).
  static std::unique_ptr<FeatureMap<D>> makeFeatures(const PointSet<D>& points,
                                                     const HilbertMapOptions& options,
                                                     const Eigen::VectorXi& labels = {});

  /// \brief The bounds of a map of data spread like `points` (non-empty): their bounding box
  /// grown by options.margin on every side (m).
  static Box<D> boundsFor(const PointSet<D>& points, const HilbertMapOptions& options);

  /// \brief The untrained map (w = 0) that fit() trains for data spread like `points`:
  /// makeFeatures(points, options, labels) over boundsFor(points, options). Also the first
  /// batch's map of a streaming fit (the first partialFit of an empty estimator). Throws
  /// InvalidArgument for no points or options out of range.
  static HilbertMap untrainedFor(const PointSet<D>& points, const HilbertMapOptions& options,
                                 const Eigen::VectorXi& labels = {});

  /// \brief untrainedFor(data.points, options, data.labels) trained for options.epochs epochs.
  static HilbertMap fit(const LabelledPoints<D>& data, const HilbertMapOptions& options,
                        const ProgressCallback& progress = {});

  /// \brief Runs `epochs` shuffled SGD passes over `data` (continuing the step-size schedule).
  void train(const LabelledPoints<D>& data, int epochs, const ProgressCallback& progress = {});

  /// \brief One streaming SGD pass over new observations (e.g. one scan), in a seeded
  /// random order.
  void partialFit(const LabelledPoints<D>& data);

  /// \brief The regularised objective averaged over `data` (for tests and diagnostics).
  double objective(const LabelledPoints<D>& data) const;

  /// \brief z = w^T phi(x).
  double logit(const Point& x) const;

  double occupancy(const Point& x) const override;
  double occupancy(const Point& x, Point& gradient) const override;  // Eq. (13)
  /// \brief Batch queries, parallel over rows; the same values as occupancy() row by row
  /// (sparse features: one support per thread, no virtual call per point).
  void occupancyBatch(const Eigen::Ref<const PointSet<D>>& x,
                      Eigen::Ref<Eigen::VectorXd> p) const override;
  void occupancyBatch(const Eigen::Ref<const PointSet<D>>& x, Eigen::Ref<Eigen::VectorXd> p,
                      Eigen::Ref<PointSet<D>> gradient) const override;
  Box<D> bounds() const override { return bounds_; }
  double resolution() const override { return features_->lengthScale(); }

  /// \brief The feature map.
  const FeatureMap<D>& features() const { return *features_; }
  /// \brief Trained weights w (M).
  const Eigen::VectorXd& weights() const { return weights_; }
  /// \brief Replaces the weights (size M; throws otherwise).
  void setWeights(const Eigen::VectorXd& w);
  /// \brief The options the map was built with.
  const HilbertMapOptions& options() const { return options_; }
  /// \brief SGD steps taken so far (drives the step-size schedule).
  std::int64_t steps() const { return steps_; }
  /// \brief Restores the step counter (when a map is loaded to continue training).
  void setSteps(std::int64_t steps) { steps_ = steps; }
  /// \brief Bytes held by the map: weights, regularisation state and the feature map.
  std::size_t memoryBytes() const;

 private:
  void trainSparseEpoch(const LabelledPoints<D>& data, SgdSchedule<D>& schedule,
                        const std::vector<std::uint32_t>& permutation, int epoch, int epochs,
                        const ProgressCallback& progress);
  /// Dense feature rows in single precision (training only; see trainDenseEpoch).
  using DenseRows = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  void trainDenseEpoch(const LabelledPoints<D>& data, const std::vector<std::uint32_t>& order,
                       const DenseRows* cache, int epoch, int epochs,
                       const ProgressCallback& progress);
  void growWeights();
  void foldScale();
  void flushRegularisation();
  void refreshQueryWeights();
  const Eigen::VectorXd& query() const {
    return features_->queryWeightsAreWeights() ? weights_ : queryWeights_;
  }

  std::unique_ptr<FeatureMap<D>> features_;
  HilbertMapOptions options_;
  Box<D> bounds_;
  Eigen::VectorXd weights_;       // w, or during sparse training u with w = exp(logScale_) u
  Eigen::VectorXd queryWeights_;  // only when the features fold weights (Nystrom)
  std::int64_t steps_ = 0;
  // Lazy regularisation state (sparse features): log of the common scale s, and for L1 the
  // running total penalty and per coordinate the penalty it has received (in units of u).
  double logScale_ = 0;
  double l1Total_ = 0;
  std::vector<double> l1Received_;
};

/// \brief What a map costs beside the space it covers.
struct MapMemory {
  double bytes = 0;             ///< HilbertMap::memoryBytes() (B)
  double observed = 0;          ///< area (2D, m^2) or volume (3D, m^3) of the lattice cells
                                ///< holding the given points; 0 for non-sparse features
  double bytesPerObserved = 0;  ///< bytes / observed (B/m^2 or B/m^3); 0 when observed is 0
  double boundingBoxGridBytes = 0;  ///< one weight per node of a dense lattice over the map's
                                    ///< bounds (B): what storage by bounding box would take
  std::int64_t blocks = 0;      ///< allocated sparse feature blocks
};

/// \brief The memory of `map` per unit of the space `points` (its training data) observe, with
/// the cell of observedMeasure = the sparse lattice spacing.
template <int D>
MapMemory mapMemory(const HilbertMap<D>& map, const PointSet<D>& points);

extern template class HilbertMap<2>;
extern template class HilbertMap<3>;
extern template MapMemory mapMemory<2>(const HilbertMap<2>&, const PointSet<2>&);
extern template MapMemory mapMemory<3>(const HilbertMap<3>&, const PointSet<3>&);

}  // namespace sfgmp
