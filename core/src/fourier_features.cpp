/// \file fourier_features.cpp
/// \brief Random Fourier features phi_j(x) = sqrt(2 / M) cos(omega_j^T x + b_j).

#include "sfgmp/fourier_features.hpp"

#include "feature_checks.hpp"
#include "sfgmp/memory_budget.hpp"
#include "sfgmp/random.hpp"

#include <cmath>
#include <string>

namespace sfgmp {

template <int D>
RandomFourierFeatures<D>::RandomFourierFeatures(int components, double gamma, std::uint64_t seed)
    : gamma_(gamma) {
  if (components <= 0)
    throw InvalidArgument("fourier features: components must be > 0, got " +
                          std::to_string(components));
  detail::requirePositive(gamma, "fourier features: gamma");
  checkMemory(components, (D + 1) * 8.0,
              "fourier features: components = " + std::to_string(components));
  Rng rng(seed);
  omega_.resize(components, D);
  phase_.resize(components);
  // The spectral density of exp(-gamma ||d||^2) is N(0, 2 gamma I).
  const double sd = std::sqrt(2.0 * gamma);
  for (int j = 0; j < components; ++j) {
    for (int i = 0; i < D; ++i) omega_(j, i) = sd * rng.normal();
    phase_[j] = rng.uniform(0.0, 2.0 * M_PI);
  }
  scale_ = std::sqrt(2.0 / components);
}

template <int D>
RandomFourierFeatures<D>::RandomFourierFeatures(const PointSet<D>& omega,
                                                const Eigen::VectorXd& phase, double gamma)
    : omega_(omega), phase_(phase), gamma_(gamma) {
  if (omega.rows() == 0 || omega.rows() != phase.size())
    throw InvalidArgument("fourier features: " + std::to_string(omega.rows()) +
                          " frequencies for " + std::to_string(phase.size()) + " phases");
  if (!omega.allFinite() || !phase.allFinite())
    throw InvalidArgument("fourier features: non-finite frequencies or phases");
  detail::requirePositive(gamma, "fourier features: gamma");
  scale_ = std::sqrt(2.0 / static_cast<double>(phase.size()));
}

template <int D>
double RandomFourierFeatures<D>::lengthScale() const {
  return 1.0 / std::sqrt(2.0 * gamma_);
}

template <int D>
void RandomFourierFeatures<D>::evaluate(const Vec<D>& x, FeatureRow<D>& row,
                                        bool withJacobian) const {
  const int m = size();
  row.reserve(m, withJacobian);
  row.size = m;
  for (int j = 0; j < m; ++j) {
    const double arg = omega_.row(j).dot(x.transpose()) + phase_[j];
    row.index[static_cast<size_t>(j)] = j;
    row.value[static_cast<size_t>(j)] = scale_ * std::cos(arg);
    if (withJacobian)
      row.jacobian[static_cast<size_t>(j)] = (-scale_ * std::sin(arg)) * omega_.row(j).transpose();
  }
}

template <int D>
double RandomFourierFeatures<D>::dot(const Eigen::VectorXd& v, const Vec<D>& x,
                                     Vec<D>* gradient) const {
  double z = 0;
  Vec<D> g = Vec<D>::Zero();
  const int m = size();
  for (int j = 0; j < m; ++j) {
    double arg = phase_[j];
    for (int i = 0; i < D; ++i) arg += omega_(j, i) * x[i];
    z += v[j] * std::cos(arg);
    if (gradient) g -= (v[j] * std::sin(arg)) * omega_.row(j).transpose();
  }
  if (gradient) *gradient = scale_ * g;
  return scale_ * z;
}

template <int D>
std::unique_ptr<FeatureMap<D>> RandomFourierFeatures<D>::clone() const {
  return std::make_unique<RandomFourierFeatures<D>>(*this);
}

template class RandomFourierFeatures<2>;
template class RandomFourierFeatures<3>;

}  // namespace sfgmp
