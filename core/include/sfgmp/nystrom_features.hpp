#pragma once
/// \file nystrom_features.hpp
/// \brief Nystrom features (Williams & Seeger 2001) for the RBF kernel of Eq. (3).

#include "sfgmp/feature_map.hpp"

#include <cstdint>

namespace sfgmp {

/// \brief How Nystrom inducing points are chosen: k-means centres of the data, a regular grid
/// over its bounding box, or a seeded uniform sample of the data points themselves (the classic
/// Nystrom choice, as scikit-learn's Nystroem).
enum class NystromCentres : int { KMeans = 0, Grid = 1, Random = 2 };

/// \brief Names of NystromCentres values.
template <>
struct EnumNames<NystromCentres> {
  static constexpr std::array<std::pair<NystromCentres, const char*>, 4> values{
      {{NystromCentres::KMeans, "kmeans"},
       {NystromCentres::Grid, "grid"},
       {NystromCentres::Random, "random"},
       {NystromCentres::KMeans, "k-means"}}};
};

/// \brief Nystrom features phi(x) = K_mm^{-1/2} k_m(x), k_m(x)_j = exp(-gamma ||x - c_j||^2).
template <int D>
class NystromFeatures final : public FeatureMap<D> {
 public:
  /// \brief Features on the given inducing points (M x D).
  NystromFeatures(const PointSet<D>& centres, double gamma);

  /// \brief Picks M inducing points from data: k-means (Lloyd, k-means++ seeding, on at most
  /// `maxSamples` points drawn with `seed`), a regular grid over the data's bounding box, or M
  /// data points drawn uniformly without replacement with `seed`.
  static PointSet<D> chooseCentres(const PointSet<D>& points, int components,
                                   NystromCentres method, std::uint64_t seed,
                                   int maxSamples = 20000);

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
