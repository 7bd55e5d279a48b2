#pragma once
/// \file nystrom_features.hpp
/// \brief Nystrom features (Williams & Seeger 2001) for the RBF kernel of Eq. (3).

#include "sfgmp/feature_map.hpp"

#include <cstdint>

namespace sfgmp {

/// \brief How Nystrom inducing points are chosen: k-means centres of the data, a regular grid
/// over its bounding box, a seeded uniform sample of the data points themselves (the classic
/// Nystrom choice, as scikit-learn's Nystroem), data points picked greedily to minimise the
/// Nystrom approximation error over a sample of the data (Smola & Schoelkopf 2000), or data
/// points picked one by one to fit the labels (supervised; Zhu & Hastie's import vectors).
enum class NystromCentres : int { KMeans = 0, Grid = 1, Random = 2, Greedy = 3, Supervised = 4 };

/// \brief Names of NystromCentres values.
template <>
struct EnumNames<NystromCentres> {
  static constexpr std::array<std::pair<NystromCentres, const char*>, 6> values{
      {{NystromCentres::KMeans, "kmeans"},
       {NystromCentres::Grid, "grid"},
       {NystromCentres::Random, "random"},
       {NystromCentres::Greedy, "greedy"},
       {NystromCentres::Supervised, "supervised"},
       {NystromCentres::KMeans, "k-means"}}};
};

/// \brief Nystrom features phi(x) = K_mm^{-1/2} k_m(x), k_m(x)_j = exp(-gamma ||x - c_j||^2).
template <int D>
class NystromFeatures final : public FeatureMap<D> {
 public:
  /// \brief Features on the given inducing points (M x D).
  NystromFeatures(const PointSet<D>& centres, double gamma);

  /// \brief Picks M inducing points from data: k-means (Lloyd, k-means++ seeding, on at most
  /// `maxSamples` points drawn with `seed`), a regular grid over the data's bounding box, M
  /// data points drawn uniformly without replacement with `seed`, or greedy (below).
  ///
  /// Greedy is Smola & Schoelkopf's sparse greedy matrix approximation on a sample S of at most
  /// `maxSamples` data points drawn with `seed`: starting from the residual R = K_SS, it picks
  /// the point p of S that most reduces the Nystrom error trace(K_SS - K_Sm K_mm^{-1} K_mS), i.e.
  /// maximises ||R e_p||^2 / R_pp, then deflates R <- R - R e_p e_p^T R / R_pp, M times. Entries of
  /// the residual below kGreedyNeglect are treated as 0 (with the RBF kernel's short range that
  /// keeps each step local). Needs the kernel's `gamma`. When S holds fewer than M points with a
  /// residual (duplicates), the rest are taken in sample order (the pseudo-inverse in the
  /// constructor ignores them).
  ///
  /// Supervised selection needs the labels (the overload below): on a sample S of at most
  /// `maxSamples` labelled points drawn with `seed`, it fits the logistic loss over S forward,
  /// one RBF k(., c) at a time, c among the first max(4 M, |S| / 15) points of S (the
  /// candidates). Each step takes the candidate whose Newton step lowers the loss the most,
  /// g_c^2 / h_c with g_c = sum_s (y_s - p_s) k(s, c) and h_c = sum_s p_s (1 - p_s) k(s, c)^2
  /// (p_s the current fit, starting from the base rate), and moves the fit along k(., c) to the
  /// loss's minimum (Newton steps from g_c / h_c, halved while the loss rises): import vector
  /// selection for kernel logistic regression (Zhu & Hastie 2005) with a boosting line search
  /// (Friedman 2001) in place of a refit. Centres go where the labels are not yet explained
  /// (walls and their free space), not where the data are merely dense. Kernel values below
  /// kSupervisedNeglect are treated as 0, so each step touches only the candidates near the pick.
  /// On data so dense that the candidates would reach more than kSupervisedMaxPairs sample
  /// points in all, the sample shrinks (to its first points, a smaller random sample) until they
  /// do not: time and memory stay bounded, and the centres do not depend on the memory budget.
  ///
  /// maxSamples = 0 takes the method's default: kKMeansSamples, kGreedySamples or
  /// kSupervisedSamples.
  static PointSet<D> chooseCentres(const PointSet<D>& points, int components,
                                   NystromCentres method, std::uint64_t seed,
                                   int maxSamples = 0, double gamma = 0.0);
  /// \brief chooseCentres() with the points' labels (1 occupied, 0 free), which supervised
  /// selection needs (the other methods ignore them; an empty vector means no labels).
  static PointSet<D> chooseCentres(const PointSet<D>& points, const Eigen::VectorXi& labels,
                                   int components, NystromCentres method, std::uint64_t seed,
                                   int maxSamples = 0, double gamma = 0.0);

  /// \brief Default sample size for k-means.
  static constexpr int kKMeansSamples = 20000;
  /// \brief Default sample size for greedy selection (its residual is a dense S x S matrix).
  static constexpr int kGreedySamples = 2000;
  /// \brief Residual entries below this are neglected by greedy selection.
  static constexpr double kGreedyNeglect = 1e-10;
  /// \brief Default sample size for supervised selection.
  static constexpr int kSupervisedSamples = 60000;
  /// \brief Kernel values below this are neglected by supervised selection.
  static constexpr double kSupervisedNeglect = 1e-4;
  /// \brief At most this many (candidate, sample point) pairs within reach (28 bytes each).
  static constexpr double kSupervisedMaxPairs = 1e7;
  /// \brief Added to each candidate's curvature h_c (and to the line search's): keeps the step
  /// finite where the fit is saturated (p_s near 0 or 1 at every point the candidate reaches).
  static constexpr double kSupervisedRidge = 1e-9;

  FeatureKind kind() const override { return FeatureKind::Nystrom; }
  int size() const override { return static_cast<int>(centres_.rows()); }
  int maxActive() const override { return size(); }
  double gamma() const override { return gamma_; }
  double lengthScale() const override;
  void evaluate(const Vec<D>& x, FeatureRow<D>& row, bool withJacobian) const override;
  bool queryWeightsAreWeights() const override { return false; }
  void queryWeights(const Eigen::VectorXd& w, Eigen::VectorXd& v) const override;
  double dot(const Eigen::VectorXd& v, const Vec<D>& x, Vec<D>* gradient) const override;
  std::size_t memoryBytes() const override {
    return static_cast<std::size_t>(centres_.size() + normalisation_.size()) * sizeof(double);
  }
  std::unique_ptr<FeatureMap<D>> clone() const override;

  /// \brief Inducing points (M x D, m).
  const PointSet<D>& centres() const { return centres_; }
  /// \brief The normalisation N = K_mm^{-1/2} (pseudo-inverse square root, M x M).
  const Eigen::MatrixXd& normalisation() const { return normalisation_; }

 private:
  PointSet<D> centres_;
  double gamma_;
  Eigen::MatrixXd normalisation_;
};

extern template class NystromFeatures<2>;
extern template class NystromFeatures<3>;

}  // namespace sfgmp
