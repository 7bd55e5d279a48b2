#pragma once
/// \file hilbert_map.hpp
/// \brief Hilbert maps: continuous occupancy by logistic regression on approximate kernel
/// features (Ramos & Ott, "Hilbert maps: scalable continuous occupancy mapping with stochastic
/// gradient descent", RSS 2015; the SFGMP paper's §III-A).

#include "sfgmp/dataset.hpp"
#include "sfgmp/features.hpp"
#include "sfgmp/occupancy_field.hpp"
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
/// features), not O(M). Every field's meaning, unit and range: OptionTable<HilbertMapOptions>.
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

  /// \brief Throws InvalidArgument naming the first option out of range.
  void validate() const;

  /// \brief Defaults that suit a building-sized 2D map (e.g. Intel-Lab) for each feature kind:
  /// sparse features use the values above; the global approximations (Fourier, Nystrom) need a
  /// wider kernel (gamma = 2 / m^2) and use 1000 (Fourier) or 300 (Nystrom) components.
  static HilbertMapOptions defaultsFor(FeatureKind kind);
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
    v(field("centres", &O::centres, "", "Nystrom: how inducing points are picked (kmeans, grid)"));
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
  }
};

/// \brief Called with (fraction done in [0, 1], a short message) during long work.
using ProgressCallback = std::function<void(double, const char*)>;

/// \brief A continuous occupancy map p(x) = sigma(w^T phi(x)) (Eq. (2)).
///
/// Concurrency (as the standard containers): const members (queries, batch queries, objective,
/// copying) may run at once from any number of threads; train(), partialFit(), setWeights()
/// and setSteps() must not overlap any other call on the same map.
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

  /// \brief Bytes a map holds per feature: weights, query weights and the lazy regulariser's
  /// two records per coordinate.
  static constexpr double kBytesPerFeature = 4 * sizeof(double);

  /// \brief Checks (sfgmp::checkMemory) that the features `options` describe over `bounds`, the
  /// map's weights and the training scratch fit the memory budget before any of it is built;
  /// throws ResourceLimit naming the option (spacing for sparse features, components otherwise),
  /// the memory it would need and the budget.
  static void checkMemoryFor(const HilbertMapOptions& options, const Box<D>& bounds);

  /// \brief The features `options` describe for data spread like `points` (the sparse grid
  /// covers their bounding box plus the margin; Nystrom centres come from them). Checks the
  /// memory first (checkMemoryFor).
  static std::unique_ptr<FeatureMap<D>> makeFeatures(const PointSet<D>& points,
                                                     const HilbertMapOptions& options);

  /// \brief Builds features for `data` and trains for options.epochs epochs.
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
  using OccupancyField<D>::occupancyBatch;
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

 private:
  void sgdStep(const Point& x, int label);
  void trainDenseEpoch(const LabelledPoints<D>& data, const std::vector<Eigen::Index>& order,
                       int epoch, int epochs, const ProgressCallback& progress);
  void flushRegularisation();
  void refreshQueryWeights();

  std::unique_ptr<FeatureMap<D>> features_;
  HilbertMapOptions options_;
  Box<D> bounds_;
  Eigen::VectorXd weights_;
  Eigen::VectorXd queryWeights_;
  std::int64_t steps_ = 0;
  // Lazy regularisation state: running log of prod (1 - eta l2), running sum of eta l1, and per
  // coordinate the value each had when last touched and the L1 penalty it has received.
  double logShrink_ = 0;
  double l1Total_ = 0;
  std::vector<double> lastLogShrink_;
  std::vector<double> l1Received_;
  FeatureRow<D> scratch_;
};

extern template class HilbertMap<2>;
extern template class HilbertMap<3>;

}  // namespace sfgmp
