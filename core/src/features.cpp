/// \file features.cpp
/// \brief Sparse grid, random Fourier and Nystrom approximations of the RBF kernel (Eq. (3)).

#include "sfgmp/features.hpp"

#include "sfgmp/memory_budget.hpp"
#include "sfgmp/random.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>

namespace sfgmp {

std::string toString(FeatureKind kind) {
  switch (kind) {
    case FeatureKind::Sparse: return "sparse";
    case FeatureKind::Fourier: return "fourier";
    case FeatureKind::Nystrom: return "nystrom";
  }
  return "unknown";
}

FeatureKind featureKindFromString(const std::string& name) {
  if (name == "sparse") return FeatureKind::Sparse;
  if (name == "fourier") return FeatureKind::Fourier;
  if (name == "nystrom") return FeatureKind::Nystrom;
  throw InvalidArgument("unknown feature type '" + name +
                        "' (expected sparse, fourier or nystrom)");
}

template <int D>
void FeatureRow<D>::reserve(int n, bool withJacobian) {
  const auto m = static_cast<size_t>(n);
  if (index.size() < m) {
    index.resize(m);
    value.resize(m);
  }
  if (withJacobian && jacobian.size() < m) jacobian.resize(m);
}

namespace {

void requirePositive(double v, const char* what) {
  if (!(v > 0) || !std::isfinite(v))
    throw InvalidArgument(std::string(what) + " must be a positive number, got " +
                          std::to_string(v));
}

// Per-axis factors of the separable RBF: exp(-gamma ||x - c||^2) = prod_i exp(-gamma dx_i^2).
constexpr int kMaxPerAxis = 64;

}  // namespace

// ------------------------------------------------------------------------------------------------
// SparseFeatures

template <int D>
SparseFeatures<D>::SparseFeatures(const Box<D>& bounds, double spacing, double gamma,
                                  double cutoff)
    : origin_(bounds.lo), spacing_(spacing), gamma_(gamma), cutoff_(cutoff) {
  requirePositive(spacing, "sparse features: spacing");
  if (!bounds.lo.allFinite() || !bounds.hi.allFinite() ||
      (bounds.hi.array() < bounds.lo.array()).any())
    throw InvalidArgument("sparse features: invalid bounds");
  for (int i = 0; i < D; ++i) {
    const double n = std::floor((bounds.hi[i] - bounds.lo[i]) / spacing) + 1;
    if (n > 1e7) throw InvalidArgument("sparse features: grid too large for spacing " +
                                       std::to_string(spacing));
    counts_[i] = static_cast<int>(n) + (bounds.lo[i] + (n - 1) * spacing < bounds.hi[i] ? 1 : 0);
  }
  init();
}

template <int D>
SparseFeatures<D>::SparseFeatures(const Vec<D>& origin, const Eigen::Matrix<int, D, 1>& counts,
                                  double spacing, double gamma, double cutoff)
    : origin_(origin), counts_(counts), spacing_(spacing), gamma_(gamma), cutoff_(cutoff) {
  if (!origin.allFinite()) throw InvalidArgument("sparse features: non-finite origin");
  requirePositive(spacing, "sparse features: spacing");
  init();
}

template <int D>
void SparseFeatures<D>::init() {
  requirePositive(gamma_, "sparse features: gamma");
  if (!(cutoff_ > 0 && cutoff_ < 1))
    throw InvalidArgument("sparse features: cutoff must lie in (0, 1), got " +
                          std::to_string(cutoff_));
  double total = 1;
  for (int i = 0; i < D; ++i) {
    if (counts_[i] <= 0)
      throw InvalidArgument("sparse features: node count " + std::to_string(counts_[i]) +
                            " on axis " + std::to_string(i));
    total *= counts_[i];
  }
  if (total > 5e8)
    throw InvalidArgument("sparse features: " + std::to_string(total) +
                          " features is more than the 5e8 supported");
  size_ = static_cast<int>(total);
  radius_ = std::sqrt(std::log(1.0 / cutoff_) / gamma_);
  // In double: a tiny gamma or spacing makes the span infinite, which no int holds.
  const double span = std::floor(2 * radius_ / spacing_) + 1;
  if (!(span <= kMaxPerAxis))
    throw InvalidArgument("sparse features: support radius " + std::to_string(radius_) +
                          " m spans more than " + std::to_string(kMaxPerAxis) +
                          " nodes of spacing " + std::to_string(spacing_) +
                          " m; raise gamma or the cutoff");
  const int perAxis = static_cast<int>(span);
  reach_ = perAxis;
  maxActive_ = 1;
  for (int i = 0; i < D; ++i) maxActive_ *= std::min(perAxis, counts_[i]);
}

template <int D>
Vec<D> SparseFeatures<D>::centre(int j) const {
  Vec<D> c;
  for (int i = 0; i < D; ++i) {
    c[i] = origin_[i] + spacing_ * (j % counts_[i]);
    j /= counts_[i];
  }
  return c;
}

namespace {

// The nodes within the support radius of x on each axis, and their 1D RBF factors.
template <int D>
struct AxisWindow {
  std::array<int, D> first{}, count{};
  std::array<std::array<double, kMaxPerAxis>, D> factor{};  // exp(-gamma d^2)
  std::array<std::array<double, kMaxPerAxis>, D> offset{};  // x_i - c_i
};

template <int D>
bool axisWindow(const Vec<D>& x, const Vec<D>& origin, const Eigen::Matrix<int, D, 1>& counts,
                double spacing, double gamma, double radius, AxisWindow<D>& w) {
  for (int i = 0; i < D; ++i) {
    const double u = (x[i] - origin[i]) / spacing;
    const double r = radius / spacing;
    // Clipped to the grid in double before any cast: a point far outside the grid (or a huge
    // one) gives window ends no int holds.
    const double loF = std::max(std::ceil(u - r), 0.0);
    const double hiF = std::min(std::floor(u + r), static_cast<double>(counts[i] - 1));
    if (!(loF <= hiF)) return false;  // also catches NaN
    const int lo = static_cast<int>(loF), hi = static_cast<int>(hiF);
    w.first[i] = lo;
    w.count[i] = std::min(hi - lo + 1, kMaxPerAxis);
    for (int k = 0; k < w.count[i]; ++k) {
      const double d = x[i] - (origin[i] + spacing * (lo + k));
      w.offset[i][k] = d;
      w.factor[i][k] = std::exp(-gamma * d * d);
    }
  }
  return true;
}

// Calls f(j, k, prod) for every node of the window: j the feature index, k[D] the offsets into
// the window, prod the unshifted kernel value.
template <int D, typename F>
void forEachNode(const AxisWindow<D>& w, const Eigen::Matrix<int, D, 1>& counts, F&& f) {
  if constexpr (D == 2) {
    for (int b = 0; b < w.count[1]; ++b) {
      const int rowBase = (w.first[1] + b) * counts[0] + w.first[0];
      const double fb = w.factor[1][b];
      for (int a = 0; a < w.count[0]; ++a) f(rowBase + a, std::array<int, 2>{a, b}, fb * w.factor[0][a]);
    }
  } else {
    for (int c = 0; c < w.count[2]; ++c) {
      const double fc = w.factor[2][c];
      for (int b = 0; b < w.count[1]; ++b) {
        const int rowBase = ((w.first[2] + c) * counts[1] + (w.first[1] + b)) * counts[0] + w.first[0];
        const double fbc = fc * w.factor[1][b];
        for (int a = 0; a < w.count[0]; ++a)
          f(rowBase + a, std::array<int, 3>{a, b, c}, fbc * w.factor[0][a]);
      }
    }
  }
}

}  // namespace

template <int D>
void SparseFeatures<D>::evaluate(const Vec<D>& x, FeatureRow<D>& row, bool withJacobian) const {
  row.size = 0;
  AxisWindow<D> w;
  if (!axisWindow<D>(x, origin_, counts_, spacing_, gamma_, radius_, w)) return;
  row.reserve(maxActive_, withJacobian);
  const double norm = 1.0 / (1.0 - cutoff_);
  forEachNode<D>(w, counts_, [&](int j, const std::array<int, D>& k, double prod) {
    if (prod <= cutoff_) return;
    const int n = row.size++;
    row.index[static_cast<size_t>(n)] = j;
    row.value[static_cast<size_t>(n)] = (prod - cutoff_) * norm;
    if (withJacobian) {
      Vec<D> g;
      for (int i = 0; i < D; ++i) g[i] = -2.0 * gamma_ * w.offset[i][k[i]] * prod * norm;
      row.jacobian[static_cast<size_t>(n)] = g;
    }
  });
}

template <int D>
double SparseFeatures<D>::dot(const Eigen::VectorXd& v, const Vec<D>& x, Vec<D>* gradient) const {
  if (gradient) gradient->setZero();
  AxisWindow<D> w;
  if (!axisWindow<D>(x, origin_, counts_, spacing_, gamma_, radius_, w)) return 0.0;
  const double norm = 1.0 / (1.0 - cutoff_);
  double z = 0;
  Vec<D> g = Vec<D>::Zero();
  forEachNode<D>(w, counts_, [&](int j, const std::array<int, D>& k, double prod) {
    if (prod <= cutoff_) return;
    const double vj = v[j];
    z += vj * (prod - cutoff_);
    if (gradient)
      for (int i = 0; i < D; ++i) g[i] += vj * w.offset[i][k[i]] * prod;
  });
  if (gradient) *gradient = (-2.0 * gamma_ * norm) * g;
  return z * norm;
}

template <int D>
std::unique_ptr<FeatureMap<D>> SparseFeatures<D>::clone() const {
  return std::make_unique<SparseFeatures<D>>(*this);
}

// ------------------------------------------------------------------------------------------------
// RandomFourierFeatures

template <int D>
RandomFourierFeatures<D>::RandomFourierFeatures(int components, double gamma, std::uint64_t seed)
    : gamma_(gamma) {
  if (components <= 0)
    throw InvalidArgument("fourier features: components must be > 0, got " +
                          std::to_string(components));
  requirePositive(gamma, "fourier features: gamma");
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
  requirePositive(gamma, "fourier features: gamma");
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

// ------------------------------------------------------------------------------------------------
// NystromFeatures

template <int D>
NystromFeatures<D>::NystromFeatures(const PointSet<D>& centres, double gamma)
    : centres_(centres), gamma_(gamma) {
  if (centres.rows() == 0) throw InvalidArgument("nystrom features: no inducing points");
  if (!centres.allFinite()) throw InvalidArgument("nystrom features: non-finite inducing points");
  requirePositive(gamma, "nystrom features: gamma");
  const Eigen::Index m = centres.rows();
  // K, its eigenvectors, the solver's workspace, the normalisation and a product: ~5 M x M.
  checkMemory(static_cast<double>(m), 5 * 8.0 * static_cast<double>(m),
              "nystrom features: " + std::to_string(m) + " inducing points (M x M matrices)");
  Eigen::MatrixXd k(m, m);
  for (Eigen::Index a = 0; a < m; ++a)
    for (Eigen::Index b = a; b < m; ++b)
      k(a, b) = k(b, a) = std::exp(-gamma * (centres.row(a) - centres.row(b)).squaredNorm());
  // N = K^{-1/2} as a pseudo-inverse square root: eigenvalues below 1e-10 of the largest are
  // dropped (as near-duplicate centres make K singular), the rest inverted.
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(k);
  const Eigen::VectorXd s = eig.eigenvalues();
  const double tol = 1e-10 * std::max(s.maxCoeff(), 1e-300);
  Eigen::VectorXd inv(m);
  for (Eigen::Index i = 0; i < m; ++i) inv[i] = s[i] > tol ? 1.0 / std::sqrt(s[i]) : 0.0;
  normalisation_ = eig.eigenvectors() * inv.asDiagonal() * eig.eigenvectors().transpose();
}

template <int D>
PointSet<D> NystromFeatures<D>::chooseCentres(const PointSet<D>& points, int components,
                                              NystromCentres method, std::uint64_t seed,
                                              int maxSamples) {
  if (components <= 0)
    throw InvalidArgument("nystrom features: components must be > 0, got " +
                          std::to_string(components));
  if (points.rows() == 0) throw InvalidArgument("nystrom features: no data to pick centres from");
  if (method == NystromCentres::Grid) {
    const Vec<D> lo = points.colwise().minCoeff().transpose();
    const Vec<D> hi = points.colwise().maxCoeff().transpose();
    const Vec<D> ext = (hi - lo).cwiseMax(1e-9);
    const double h = std::pow(ext.prod() / components, 1.0 / D);
    Eigen::Matrix<int, D, 1> n;
    int total = 1;
    for (int i = 0; i < D; ++i) {
      n[i] = std::max(1, static_cast<int>(std::lround(ext[i] / h)));
      total *= n[i];
    }
    PointSet<D> c(total, D);
    for (int j = 0; j < total; ++j) {
      int r = j;
      for (int i = 0; i < D; ++i) {
        const int k = r % n[i];
        r /= n[i];
        c(j, i) = lo[i] + ext[i] * (n[i] == 1 ? 0.5 : static_cast<double>(k) / (n[i] - 1));
      }
    }
    return c;
  }
  // k-means on a seeded subsample: k-means++ seeding, then Lloyd iterations.
  Rng rng(seed);
  const Eigen::Index n = points.rows();
  const Eigen::Index ns = std::min<Eigen::Index>(n, std::max(maxSamples, components));
  PointSet<D> sample(ns, D);
  if (ns == n) {
    sample = points;
  } else {
    std::vector<Eigen::Index> idx(static_cast<size_t>(n));
    for (Eigen::Index i = 0; i < n; ++i) idx[static_cast<size_t>(i)] = i;
    for (Eigen::Index i = 0; i < ns; ++i) {  // partial Fisher-Yates
      const auto j = i + static_cast<Eigen::Index>(rng.below(static_cast<std::uint64_t>(n - i)));
      std::swap(idx[static_cast<size_t>(i)], idx[static_cast<size_t>(j)]);
      sample.row(i) = points.row(idx[static_cast<size_t>(i)]);
    }
  }
  if (ns < components)
    throw InvalidArgument("nystrom features: " + std::to_string(components) +
                          " k-means centres requested from only " + std::to_string(ns) +
                          " points");
  PointSet<D> c(components, D);
  Eigen::VectorXd d2 = Eigen::VectorXd::Constant(ns, std::numeric_limits<double>::infinity());
  c.row(0) = sample.row(static_cast<Eigen::Index>(rng.below(static_cast<std::uint64_t>(ns))));
  for (int k = 1; k < components; ++k) {
    for (Eigen::Index i = 0; i < ns; ++i)
      d2[i] = std::min(d2[i], (sample.row(i) - c.row(k - 1)).squaredNorm());
    const double total = d2.sum();
    double target = rng.uniform() * total;
    Eigen::Index pick = ns - 1;
    for (Eigen::Index i = 0; i < ns; ++i) {
      target -= d2[i];
      if (target < 0) {
        pick = i;
        break;
      }
    }
    c.row(k) = sample.row(pick);
  }
  std::vector<int> assign(static_cast<size_t>(ns), -1);
  for (int iter = 0; iter < 25; ++iter) {
    bool changed = false;
#pragma omp parallel for schedule(static) reduction(|| : changed)
    for (Eigen::Index i = 0; i < ns; ++i) {
      int best = 0;
      double bestD = std::numeric_limits<double>::infinity();
      for (int k = 0; k < components; ++k) {
        const double d = (sample.row(i) - c.row(k)).squaredNorm();
        if (d < bestD) {
          bestD = d;
          best = k;
        }
      }
      if (assign[static_cast<size_t>(i)] != best) {
        assign[static_cast<size_t>(i)] = best;
        changed = true;
      }
    }
    if (!changed) break;
    PointSet<D> sum = PointSet<D>::Zero(components, D);
    std::vector<int> count(static_cast<size_t>(components), 0);
    for (Eigen::Index i = 0; i < ns; ++i) {
      sum.row(assign[static_cast<size_t>(i)]) += sample.row(i);
      ++count[static_cast<size_t>(assign[static_cast<size_t>(i)])];
    }
    for (int k = 0; k < components; ++k)
      if (count[static_cast<size_t>(k)] > 0) c.row(k) = sum.row(k) / count[static_cast<size_t>(k)];
  }
  return c;
}

template <int D>
double NystromFeatures<D>::lengthScale() const {
  return 1.0 / std::sqrt(2.0 * gamma_);
}

template <int D>
void NystromFeatures<D>::evaluate(const Vec<D>& x, FeatureRow<D>& row, bool withJacobian) const {
  const int m = size();
  row.reserve(m, withJacobian);
  row.size = m;
  // phi = N k(x), d phi / dx = N dk/dx with dk_j/dx = -2 gamma (x - c_j) k_j.
  Eigen::VectorXd k(m);
  Eigen::Matrix<double, Eigen::Dynamic, D> dk(m, D);
  for (int j = 0; j < m; ++j) {
    const Vec<D> d = x - centres_.row(j).transpose();
    k[j] = std::exp(-gamma_ * d.squaredNorm());
    if (withJacobian) dk.row(j) = (-2.0 * gamma_ * k[j]) * d.transpose();
  }
  const Eigen::VectorXd phi = normalisation_ * k;
  Eigen::Matrix<double, Eigen::Dynamic, D> jac;
  if (withJacobian) jac = normalisation_ * dk;
  for (int j = 0; j < m; ++j) {
    row.index[static_cast<size_t>(j)] = j;
    row.value[static_cast<size_t>(j)] = phi[j];
    if (withJacobian) row.jacobian[static_cast<size_t>(j)] = jac.row(j).transpose();
  }
}

template <int D>
void NystromFeatures<D>::queryWeights(const Eigen::VectorXd& w, Eigen::VectorXd& v) const {
  v.noalias() = normalisation_.transpose() * w;
}

template <int D>
double NystromFeatures<D>::dot(const Eigen::VectorXd& v, const Vec<D>& x, Vec<D>* gradient) const {
  double z = 0;
  Vec<D> g = Vec<D>::Zero();
  const int m = size();
  for (int j = 0; j < m; ++j) {
    Vec<D> d;
    double r2 = 0;
    for (int i = 0; i < D; ++i) {
      d[i] = x[i] - centres_(j, i);
      r2 += d[i] * d[i];
    }
    const double kj = v[j] * std::exp(-gamma_ * r2);
    z += kj;
    if (gradient) g += kj * d;
  }
  if (gradient) *gradient = -2.0 * gamma_ * g;
  return z;
}

template <int D>
std::unique_ptr<FeatureMap<D>> NystromFeatures<D>::clone() const {
  return std::make_unique<NystromFeatures<D>>(*this);
}

template struct FeatureRow<2>;
template struct FeatureRow<3>;
template class SparseFeatures<2>;
template class SparseFeatures<3>;
template class RandomFourierFeatures<2>;
template class RandomFourierFeatures<3>;
template class NystromFeatures<2>;
template class NystromFeatures<3>;

}  // namespace sfgmp
