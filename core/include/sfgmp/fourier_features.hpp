#pragma once
/// \file fourier_features.hpp
/// \brief Random Fourier features (Rahimi & Recht 2008) for the RBF kernel of Eq. (3).

#include "sfgmp/feature_map.hpp"

#include <cstdint>

namespace sfgmp {

/// \brief Random Fourier features phi_j(x) = sqrt(2 / M) cos(omega_j^T x + b_j),
/// omega_j ~ N(0, 2 gamma I), b_j ~ U[0, 2 pi) (Rahimi & Recht 2008).
template <int D>
class RandomFourierFeatures final : public FeatureMap<D> {
 public:
  /// \brief M features for exp(-gamma ||x - x'||^2), drawn with `seed`.
  RandomFourierFeatures(int components, double gamma, std::uint64_t seed);
  /// \brief Features with given frequencies (M x D) and phases (M), as read back from a file.
  RandomFourierFeatures(const PointSet<D>& omega, const Eigen::VectorXd& phase, double gamma);

  FeatureKind kind() const override { return FeatureKind::Fourier; }
  int size() const override { return static_cast<int>(phase_.size()); }
  int maxActive() const override { return size(); }
  double gamma() const override { return gamma_; }
  double lengthScale() const override;
  void evaluate(const Vec<D>& x, FeatureRow<D>& row, bool withJacobian) const override;
  double dot(const Eigen::VectorXd& v, const Vec<D>& x, Vec<D>* gradient) const override;
  std::size_t memoryBytes() const override {
    return static_cast<std::size_t>(omega_.size() + phase_.size()) * sizeof(double);
  }
  std::unique_ptr<FeatureMap<D>> clone() const override;

  /// \brief Frequencies omega (M x D, 1/m).
  const PointSet<D>& omega() const { return omega_; }
  /// \brief Phases b (M, rad).
  const Eigen::VectorXd& phase() const { return phase_; }

 private:
  PointSet<D> omega_;
  Eigen::VectorXd phase_;
  double gamma_;
  double scale_;
};

extern template class RandomFourierFeatures<2>;
extern template class RandomFourierFeatures<3>;

}  // namespace sfgmp
