/// \file hilbert_map.cpp
/// \brief Logistic regression on kernel features trained by SGD (Ramos & Ott 2015), Eqs. (2), (13).

#include "sfgmp/hilbert_map.hpp"

#include "sfgmp/memory_budget.hpp"
#include "sfgmp/random.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <string>

namespace sfgmp {
namespace {

// Points whose dense features (Fourier, Nystrom) are computed at once in trainDenseEpoch.
constexpr Eigen::Index kDenseChunk = 1024;

double sigmoid(double z) {
  if (z >= 0) return 1.0 / (1.0 + std::exp(-z));
  const double e = std::exp(z);
  return e / (1.0 + e);
}

// log(1 + exp(z)), stable for large |z|.
double softplus(double z) { return z > 0 ? z + std::log1p(std::exp(-z)) : std::log1p(std::exp(z)); }

std::string num(double v) { return std::to_string(v); }

// A value as a person would write it in an option ("0.0001", "12.5").
std::string shortNum(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

}  // namespace

void HilbertMapOptions::validate() const {
  validateFields(*this);
  if (learningRate * l2 >= 1)
    throw InvalidArgument("HilbertMapOptions: learningRate * l2 must be < 1 (got " +
                          num(learningRate * l2) + ")");
}

HilbertMapOptions HilbertMapOptions::defaultsFor(FeatureKind kind) {
  HilbertMapOptions o;
  o.features = kind;
  if (kind != FeatureKind::Sparse) {
    o.gamma = 2.0;
    o.components = kind == FeatureKind::Fourier ? 1000 : 300;
  }
  return o;
}

template <int D>
HilbertMap<D>::HilbertMap(std::unique_ptr<FeatureMap<D>> features,
                          const HilbertMapOptions& options, const Box<D>& bounds)
    : features_(std::move(features)), options_(options), bounds_(bounds) {
  if (!features_) throw InvalidArgument("HilbertMap: no feature map");
  options_.validate();
  const int m = features_->size();
  checkMemory(m, kBytesPerFeature,
              "Hilbert map of " + toString(features_->kind()) + " features: weights and state");
  weights_ = Eigen::VectorXd::Zero(m);
  lastLogShrink_.assign(static_cast<size_t>(m), 0.0);
  l1Received_.assign(static_cast<size_t>(m), 0.0);
  refreshQueryWeights();
}

template <int D>
HilbertMap<D>::HilbertMap(const HilbertMap& o)
    : features_(o.features_->clone()),
      options_(o.options_),
      bounds_(o.bounds_),
      weights_(o.weights_),
      queryWeights_(o.queryWeights_),
      steps_(o.steps_),
      logShrink_(o.logShrink_),
      l1Total_(o.l1Total_),
      lastLogShrink_(o.lastLogShrink_),
      l1Received_(o.l1Received_) {}

template <int D>
HilbertMap<D>& HilbertMap<D>::operator=(const HilbertMap& o) {
  if (this != &o) *this = HilbertMap(o);
  return *this;
}

template <int D>
void HilbertMap<D>::checkMemoryFor(const HilbertMapOptions& options, const Box<D>& bounds) {
  const double m = options.components;
  switch (options.features) {
    case FeatureKind::Sparse: {
      double nodes = 1;
      std::string extent;
      for (int i = 0; i < D; ++i) {
        nodes *= std::floor((bounds.hi[i] - bounds.lo[i]) / options.spacing) + 2;
        extent += (i ? " x " : "") + shortNum(bounds.hi[i] - bounds.lo[i]);
      }
      checkMemory(nodes, kBytesPerFeature,
                  "option spacing = " + shortNum(options.spacing) + " m (sparse features over " +
                      extent + " m: " + formatCount(nodes) + " grid nodes)");
      return;
    }
    case FeatureKind::Fourier:
      // Frequencies and phases, the map's state, and the SGD's block of feature rows.
      checkMemory(m, (D + 1) * 8.0 + kBytesPerFeature + 8.0 * (kDenseChunk + 1),
                  "option components = " + std::to_string(options.components) +
                      " (fourier features: frequencies, weights and " +
                      std::to_string(kDenseChunk) + "-point feature blocks)");
      return;
    case FeatureKind::Nystrom:
      // About five M x M matrices while K_mm^{-1/2} is computed (K, its eigenvectors, the
      // solver's workspace, the normalisation and a product), plus two feature-row blocks.
      checkMemory(m, 5 * 8.0 * m + D * 8.0 + kBytesPerFeature + 2 * 8.0 * kDenseChunk,
                  "option components = " + std::to_string(options.components) +
                      " (nystrom features: M x M kernel matrices)");
      return;
  }
}

template <int D>
std::unique_ptr<FeatureMap<D>> HilbertMap<D>::makeFeatures(const PointSet<D>& points,
                                                           const HilbertMapOptions& options) {
  options.validate();
  if (points.rows() == 0) throw InvalidArgument("HilbertMap: no training points");
  Box<D> extent;
  extent.lo = points.colwise().minCoeff().transpose().array() - options.margin;
  extent.hi = points.colwise().maxCoeff().transpose().array() + options.margin;
  checkMemoryFor(options, extent);
  switch (options.features) {
    case FeatureKind::Sparse:
      return std::make_unique<SparseFeatures<D>>(extent, options.spacing, options.gamma,
                                                 options.cutoff);
    case FeatureKind::Fourier:
      return std::make_unique<RandomFourierFeatures<D>>(options.components, options.gamma,
                                                        options.seed);
    case FeatureKind::Nystrom:
      return std::make_unique<NystromFeatures<D>>(
          NystromFeatures<D>::chooseCentres(points, options.components, options.centres,
                                            options.seed),
          options.gamma);
  }
  throw InvalidArgument("HilbertMap: unknown feature kind");
}

template <int D>
HilbertMap<D> HilbertMap<D>::fit(const LabelledPoints<D>& data, const HilbertMapOptions& options,
                                 const ProgressCallback& progress) {
  data.validate("training data");
  if (data.size() == 0) throw InvalidArgument("HilbertMap::fit: no training points");
  Box<D> bounds = data.bounds();
  bounds.lo.array() -= options.margin;
  bounds.hi.array() += options.margin;
  HilbertMap map(makeFeatures(data.points, options), options, bounds);
  map.train(data, options.epochs, progress);
  return map;
}

template <int D>
void HilbertMap<D>::sgdStep(const Point& x, int label) {
  const double t = static_cast<double>(steps_);
  const double eta =
      options_.learningRate / std::pow(1.0 + t / options_.decaySteps, options_.decayPower);
  features_->evaluate(x, scratch_, false);
  const int n = scratch_.size;
  const bool useL2 = options_.l2 > 0, useL1 = options_.l1 > 0;
  const double stepShrink = useL2 ? std::log1p(-eta * options_.l2) : 0.0;
  const double logShrinkAfter = logShrink_ + stepShrink;
  // Bring the touched coordinates up to date with the L2 shrinkage of the steps they missed.
  double z = 0;
  for (int k = 0; k < n; ++k) {
    const int j = scratch_.index[static_cast<size_t>(k)];
    double& w = weights_[j];
    if (useL2) w *= std::exp(logShrink_ - lastLogShrink_[static_cast<size_t>(j)]);
    z += w * scratch_.value[static_cast<size_t>(k)];
  }
  // d/dz [log(1 + e^z) - y z] = sigma(z) - y.
  const double g = eta * (sigmoid(z) - label);
  const double shrinkNow = useL2 ? std::exp(stepShrink) : 1.0;
  if (useL1) l1Total_ += eta * options_.l1;
  for (int k = 0; k < n; ++k) {
    const int j = scratch_.index[static_cast<size_t>(k)];
    double& w = weights_[j];
    w = (w - g * scratch_.value[static_cast<size_t>(k)]) * shrinkNow;
    lastLogShrink_[static_cast<size_t>(j)] = logShrinkAfter;
    if (useL1) {  // cumulative L1 penalty (Tsuruoka, Tsujii & Ananiadou 2009)
      double& q = l1Received_[static_cast<size_t>(j)];
      const double before = w;
      if (w > 0) w = std::max(0.0, w - (l1Total_ + q));
      else if (w < 0) w = std::min(0.0, w + (l1Total_ - q));
      q += w - before;
    }
  }
  logShrink_ = logShrinkAfter;
  ++steps_;
}

template <int D>
void HilbertMap<D>::flushRegularisation() {
  const Eigen::Index m = weights_.size();
  for (Eigen::Index j = 0; j < m; ++j) {
    const auto u = static_cast<size_t>(j);
    double& w = weights_[j];
    if (options_.l2 > 0) w *= std::exp(logShrink_ - lastLogShrink_[u]);
    lastLogShrink_[u] = logShrink_;
    if (options_.l1 > 0) {
      const double before = w;
      if (w > 0) w = std::max(0.0, w - (l1Total_ + l1Received_[u]));
      else if (w < 0) w = std::min(0.0, w + (l1Total_ - l1Received_[u]));
      l1Received_[u] += w - before;
    }
  }
}

template <int D>
void HilbertMap<D>::refreshQueryWeights() {
  features_->queryWeights(weights_, queryWeights_);
}

template <int D>
void HilbertMap<D>::trainDenseEpoch(const LabelledPoints<D>& data,
                                    const std::vector<Eigen::Index>& order, int epoch, int epochs,
                                    const ProgressCallback& progress) {
  // Dense features (Fourier, Nystrom) touch every coordinate at every step. Features are computed
  // for chunks of points at once with matrix products (Nystrom's phi = N k(x) would cost O(M^2)
  // per point otherwise); the SGD steps stay sequential. L2 shrinkage is folded into a scalar,
  // w = scale * u, so a step costs O(M) without touching every weight twice.
  const Eigen::Index n = data.size();
  const int m = features_->size();
  const Eigen::Index chunk = kDenseChunk;
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> phi(chunk, m);
  PointSet<D> x(chunk, D);
  for (int j = 0; j < m; ++j)
    if (options_.l2 > 0) lastLogShrink_[static_cast<size_t>(j)] = logShrink_;
  double scale = 1.0;
  Eigen::VectorXd u = weights_;
  for (Eigen::Index s = 0; s < n; s += chunk) {
    const Eigen::Index c = std::min(chunk, n - s);
    for (Eigen::Index i = 0; i < c; ++i) x.row(i) = data.points.row(order[static_cast<size_t>(s + i)]);
    if (const auto* ny = dynamic_cast<const NystromFeatures<D>*>(features_.get())) {
      Eigen::MatrixXd k(c, m);
#pragma omp parallel for schedule(static)
      for (Eigen::Index i = 0; i < c; ++i)
        for (int j = 0; j < m; ++j)
          k(i, j) = std::exp(-ny->gamma() * (x.row(i) - ny->centres().row(j)).squaredNorm());
      phi.topRows(c).noalias() = k * ny->normalisation().transpose();
    } else if (const auto* rf = dynamic_cast<const RandomFourierFeatures<D>*>(features_.get())) {
      const double a = std::sqrt(2.0 / m);
#pragma omp parallel for schedule(static)
      for (Eigen::Index i = 0; i < c; ++i)
        for (int j = 0; j < m; ++j)
          phi(i, j) = a * std::cos(rf->omega().row(j).dot(x.row(i)) + rf->phase()[j]);
    } else {
      throw InvalidArgument("HilbertMap: unsupported dense feature map");
    }
    for (Eigen::Index i = 0; i < c; ++i) {
      const double t = static_cast<double>(steps_);
      const double eta =
          options_.learningRate / std::pow(1.0 + t / options_.decaySteps, options_.decayPower);
      const double z = scale * phi.row(i).dot(u);
      const double g = eta * (sigmoid(z) - data.labels[order[static_cast<size_t>(s + i)]]);
      u.noalias() -= (g / scale) * phi.row(i).transpose();
      if (options_.l2 > 0) {
        scale *= 1.0 - eta * options_.l2;
        logShrink_ += std::log1p(-eta * options_.l2);
      }
      if (options_.l1 > 0) {
        const double l = eta * options_.l1 / scale;
        u = u.unaryExpr([l](double w) { return w > l ? w - l : (w < -l ? w + l : 0.0); });
      }
      if (scale < 1e-100) {  // renormalise long before underflow
        u *= scale;
        scale = 1.0;
      }
      ++steps_;
    }
    if (progress) progress((epoch + static_cast<double>(s + c) / n) / epochs, "sgd");
  }
  weights_ = scale * u;
  std::fill(lastLogShrink_.begin(), lastLogShrink_.end(), logShrink_);
}

template <int D>
void HilbertMap<D>::train(const LabelledPoints<D>& data, int epochs,
                          const ProgressCallback& progress) {
  data.validate("training data");
  if (epochs < 0) throw InvalidArgument("HilbertMap::train: epochs must be >= 0");
  const Eigen::Index n = data.size();
  std::vector<Eigen::Index> order(static_cast<size_t>(n));
  const bool dense = features_->kind() != FeatureKind::Sparse;
  for (int e = 0; e < epochs; ++e) {
    std::iota(order.begin(), order.end(), Eigen::Index{0});
    Rng rng(options_.seed ^ mixSeed(static_cast<std::uint64_t>(steps_) + 0x5eedULL));
    shuffle(order.begin(), order.end(), rng);
    const Eigen::Index reportEvery = std::max<Eigen::Index>(1, n / 50);
    if (dense) {
      trainDenseEpoch(data, order, e, epochs, progress);
      continue;
    }
    for (Eigen::Index i = 0; i < n; ++i) {
      const Eigen::Index k = order[static_cast<size_t>(i)];
      sgdStep(Point(data.points.row(k).transpose()), data.labels[k]);
      if (progress && (i + 1) % reportEvery == 0)
        progress((e + static_cast<double>(i + 1) / n) / epochs, "sgd");
    }
  }
  flushRegularisation();
  refreshQueryWeights();
  this->bumpRevision();
}

template <int D>
void HilbertMap<D>::partialFit(const LabelledPoints<D>& data) {
  train(data, 1);
}

template <int D>
double HilbertMap<D>::objective(const LabelledPoints<D>& data) const {
  if (data.size() == 0) throw InvalidArgument("HilbertMap::objective: no points");
  double loss = 0;
  for (Eigen::Index i = 0; i < data.size(); ++i) {
    const double z = logit(Point(data.points.row(i).transpose()));
    loss += softplus(z) - data.labels[i] * z;
  }
  return loss / static_cast<double>(data.size()) + 0.5 * options_.l2 * weights_.squaredNorm() +
         options_.l1 * weights_.template lpNorm<1>();
}

template <int D>
double HilbertMap<D>::logit(const Point& x) const {
  return features_->dot(queryWeights_, x, nullptr);
}

template <int D>
double HilbertMap<D>::occupancy(const Point& x) const {
  return sigmoid(features_->dot(queryWeights_, x, nullptr));  // Eq. (2)
}

template <int D>
double HilbertMap<D>::occupancy(const Point& x, Point& gradient) const {
  Point dz;
  const double p = sigmoid(features_->dot(queryWeights_, x, &dz));
  gradient = (p * (1.0 - p)) * dz;  // Eq. (13)
  return p;
}

template <int D>
void HilbertMap<D>::setWeights(const Eigen::VectorXd& w) {
  if (w.size() != features_->size())
    throw InvalidArgument("HilbertMap::setWeights: " + std::to_string(w.size()) +
                          " weights for " + std::to_string(features_->size()) + " features");
  if (!w.allFinite()) throw InvalidArgument("HilbertMap::setWeights: non-finite weights");
  weights_ = w;
  std::fill(lastLogShrink_.begin(), lastLogShrink_.end(), logShrink_);
  std::fill(l1Received_.begin(), l1Received_.end(), 0.0);
  l1Total_ = 0;
  refreshQueryWeights();
  this->bumpRevision();
}

template class HilbertMap<2>;
template class HilbertMap<3>;

}  // namespace sfgmp
