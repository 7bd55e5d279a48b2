/// \file hilbert_map.cpp
/// \brief Logistic regression on kernel features trained by SGD (Ramos & Ott 2015), Eqs. (2), (13).

#include "sfgmp/hilbert_map.hpp"

#include "sfgmp/memory_budget.hpp"
#include "sfgmp/random.hpp"

#ifdef _OPENMP
#include <omp.h>
#endif

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <string>

namespace sfgmp {
namespace {

// Points whose dense features (Fourier, Nystrom) are computed at once in trainDenseEpoch.
constexpr Eigen::Index kDenseChunk = 1024;
constexpr double kNystromRowNeglect = 1e-9;
constexpr Eigen::Index kPrefetchRows = 4;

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

HilbertMapOptions HilbertMapOptions::defaultsFor(FeatureKind kind, double dataResolution) {
  if (!(dataResolution >= 0) || !std::isfinite(dataResolution))
    throw InvalidArgument("HilbertMapOptions::defaultsFor: data resolution must be >= 0, got " +
                          num(dataResolution));
  HilbertMapOptions o;
  o.features = kind;
  if (kind != FeatureKind::Sparse) {
    o.gamma = 2.0;
    o.components = kind == FeatureKind::Fourier ? 1000 : 300;
    o.learningRate = 5.0;
    o.decaySteps = 3.0e4;
    o.epochs = 5;
    o.centres = NystromCentres::Supervised;
  } else if (dataResolution > o.spacing) {
    o.spacing = dataResolution;
    o.gamma = defaultGammaFor(o.spacing);
  }
  return o;
}

HilbertMapOptions HilbertMapOptions::withGiven(const HilbertMapOptions& values,
                                                const std::vector<std::string>& given,
                                                double dataResolution) {
  HilbertMapOptions o = defaultsFor(values.features, dataResolution);
  const std::vector<std::string> paths = fieldPaths<HilbertMapOptions>();
  auto isGiven = [&](const std::string& path) {
    return std::find(given.begin(), given.end(), path) != given.end();
  };
  for (const std::string& g : given)
    if (std::find(paths.begin(), paths.end(), g) == paths.end())
      throw InvalidArgument("HilbertMapOptions has no field '" + g + "'");
  OptionTable<HilbertMapOptions>::visit([&](const auto& fld) {
    if (isGiven(fld.info.name)) o.*(fld.member) = values.*(fld.member);
  });
  if (o.features == FeatureKind::Sparse && isGiven("spacing") && !isGiven("gamma"))
    o.gamma = defaultGammaFor(o.spacing);
  return o;
}

double HilbertMapOptions::defaultGammaFor(double spacing) {
  const HilbertMapOptions o;
  return o.gamma * (o.spacing * o.spacing) / (spacing * spacing);
}

namespace {

// A phase with fewer steps than this runs on one thread (the result is the same either way).
constexpr std::size_t kMinParallelPhase = 256;

int trainingThreads(int requested) {
#ifdef _OPENMP
  return requested > 0 ? requested : omp_get_max_threads();
#else
  (void)requested;
  return 1;
#endif
}

int threadIndex() {
#ifdef _OPENMP
  return omp_get_thread_num();
#else
  return 0;
#endif
}

}  // namespace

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
  if (options_.l1 > 0) l1Received_.assign(static_cast<std::size_t>(m), 0.0);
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
      logScale_(o.logScale_),
      l1Total_(o.l1Total_),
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
    case FeatureKind::Sparse:
      (void)bounds;  // blocks follow the data: checked as they are allocated
      return;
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
                                                           const HilbertMapOptions& options,
                                                           const Eigen::VectorXi& labels) {
  options.validate();
  const Box<D> extent = boundsFor(points, options);  // throws for no points
  const Vec<D> origin = extent.lo;
  checkMemoryFor(options, extent);
  switch (options.features) {
    case FeatureKind::Sparse: {
      auto f = std::make_unique<SparseFeatures<D>>(origin, options.spacing, options.gamma,
                                                   options.cutoff);
      f->allocate(points, kBytesPerFeature,
                  "option spacing = " + shortNum(options.spacing) + " m (sparse features for " +
                      formatCount(static_cast<double>(points.rows())) + " points)");
      return f;
    }
    case FeatureKind::Fourier:
      return std::make_unique<RandomFourierFeatures<D>>(options.components, options.gamma,
                                                        options.seed);
    case FeatureKind::Nystrom:
      return std::make_unique<NystromFeatures<D>>(
          NystromFeatures<D>::chooseCentres(points, labels, options.components, options.centres,
                                            options.seed, 0, options.gamma),
          options.gamma);
  }
  throw InvalidArgument("HilbertMap: unknown feature kind");
}

template <int D>
HilbertMap<D> HilbertMap<D>::fit(const LabelledPoints<D>& data, const HilbertMapOptions& options,
                                 const ProgressCallback& progress) {
  data.validate("training data");
  if (data.size() == 0) throw InvalidArgument("HilbertMap::fit: no training points");
  HilbertMap map = untrainedFor(data.points, options, data.labels);
  map.train(data, options.epochs, progress);
  return map;
}

template <int D>
Box<D> HilbertMap<D>::boundsFor(const PointSet<D>& points, const HilbertMapOptions& options) {
  if (points.rows() == 0) throw InvalidArgument("HilbertMap: no training points");
  Box<D> bounds;
  bounds.lo = points.colwise().minCoeff().transpose().array() - options.margin;
  bounds.hi = points.colwise().maxCoeff().transpose().array() + options.margin;
  return bounds;
}

template <int D>
HilbertMap<D> HilbertMap<D>::untrainedFor(const PointSet<D>& points,
                                          const HilbertMapOptions& options,
                                          const Eigen::VectorXi& labels) {
  std::unique_ptr<FeatureMap<D>> features = makeFeatures(points, options, labels);
  return HilbertMap(std::move(features), options, boundsFor(points, options));
}

template <int D>
void HilbertMap<D>::growWeights() {
  const Eigen::Index old = weights_.size(), m = features_->size();
  if (m <= old) return;
  weights_.conservativeResize(m);
  weights_.tail(m - old).setZero();
  if (options_.l1 > 0) l1Received_.resize(static_cast<std::size_t>(m), 0.0);
}

template <int D>
void HilbertMap<D>::foldScale() {
  if (logScale_ == 0) return;
  const double s = std::exp(logScale_);
  weights_ *= s;
  for (double& q : l1Received_) q *= s;
  l1Total_ *= s;
  logScale_ = 0;
}

template <int D>
void HilbertMap<D>::flushRegularisation() {
  // The L1 penalty that coordinates not touched since have not received yet (Tsuruoka et al.).
  if (options_.l1 > 0) {
    const Eigen::Index m = weights_.size();
    for (Eigen::Index j = 0; j < m; ++j) {
      double& w = weights_[j];
      double& q = l1Received_[static_cast<std::size_t>(j)];
      const double before = w;
      if (w > 0) w = std::max(0.0, w - (l1Total_ + q));
      else if (w < 0) w = std::min(0.0, w + (l1Total_ - q));
      q += w - before;
    }
  }
  foldScale();
}

template <int D>
void HilbertMap<D>::refreshQueryWeights() {
  if (features_->queryWeightsAreWeights())
    queryWeights_.resize(0);
  else
    features_->queryWeights(weights_, queryWeights_);
}

template <int D>
void HilbertMap<D>::trainSparseEpoch(const LabelledPoints<D>& data, SgdSchedule<D>& schedule,
                                     const std::vector<std::uint32_t>& permutation, int epoch,
                                     int epochs, const ProgressCallback& progress) {
  const auto& f = static_cast<const SparseFeatures<D>&>(*features_);
  const std::size_t n = permutation.size();
  const bool useL2 = options_.l2 > 0, useL1 = options_.l1 > 0;
  auto stepSize = [&](std::size_t t) {
    const double steps = static_cast<double>(steps_) + static_cast<double>(t);
    const double decay = 1.0 + steps / options_.decaySteps;
    return options_.learningRate /
           (options_.decayPower == 1.0 ? decay : std::pow(decay, options_.decayPower));
  };
  // Rounds are cut for the L2 scale only when an epoch could shrink it that much at all.
  std::function<double(std::size_t)> logShrink;
  if (useL2 && static_cast<double>(n) * options_.learningRate * options_.l2 >
                   SgdSchedule<D>::kMaxRoundShrink)
    logShrink = [&](std::size_t t) { return std::log1p(-stepSize(t) * options_.l2); };
  const std::vector<std::size_t> ends = SgdSchedule<D>::roundEnds(n, logShrink);
  schedule.build(permutation, ends);
  const auto& order = schedule.order();
  const auto& position = schedule.permutationPosition();
  const auto& groupStart = schedule.groupStart();
  const auto& phaseStart = schedule.phaseStart();

  const int threads = trainingThreads(options_.threads);
  using Support = typename SparseFeatures<D>::Support;
  std::vector<Support> supports(static_cast<std::size_t>(threads));
  std::vector<double> eta, scale, l1Cumulative;
  double* u = weights_.data();
  double* received = l1Received_.data();
  const double l1 = options_.l1, l2 = options_.l2;

  // One step at visit t = first + k (with the step size of its permutation position): z = s u^T phi, w <- (w - eta (sigma(z) - y) phi)
  // (1 - eta l2) as u <- u - eta (sigma(z) - y) phi / s with s <- s (1 - eta l2); then the
  // cumulative L1 penalty on the touched coordinates.
  auto step = [&](std::uint32_t p, std::size_t k, Support& support) {
    if (!f.support(Point(data.points.row(p).transpose()), support)) return;
    const double s = scale[k];
    const double g = eta[k] * (sigmoid(s * f.dot(support, u)) - data.labels[p]) / s;
    f.axpy(support, -g, u);
    if (useL1) {
      const double total = l1Cumulative[k];
      f.forEachActive(support, [&](int j, double) {
        double& w = u[j];
        double& q = received[j];
        const double before = w;
        if (w > 0) w = std::max(0.0, w - (total + q));
        else if (w < 0) w = std::min(0.0, w + (total - q));
        q += w - before;
      });
    }
  };

  for (std::size_t r = 0; r < ends.size(); ++r) {
    const std::size_t first = r == 0 ? 0 : ends[r - 1], count = ends[r] - first;
    if (logScale_ < -SgdSchedule<D>::kMaxRoundShrink) foldScale();
    eta.resize(count);
    scale.resize(count);
    if (useL1) l1Cumulative.resize(count);
    double logScale = logScale_;
    for (std::size_t k = 0; k < count; ++k) {
      eta[k] = stepSize(position[first + k]);
      scale[k] = std::exp(logScale);
      if (useL2) logScale += std::log1p(-eta[k] * l2);
      if (useL1) {
        l1Total_ += eta[k] * l1 / std::exp(logScale);  // in units of u after this step's shrink
        l1Cumulative[k] = l1Total_;
      }
    }
    for (int colour = 0; colour < SgdSchedule<D>::kColours; ++colour) {
      const std::size_t phase = r * SgdSchedule<D>::kColours + static_cast<std::size_t>(colour);
      const auto g0 = static_cast<std::ptrdiff_t>(phaseStart[phase]);
      const auto g1 = static_cast<std::ptrdiff_t>(phaseStart[phase + 1]);
      const std::size_t steps = groupStart[static_cast<std::size_t>(g1)] - groupStart[static_cast<std::size_t>(g0)];
      if (threads > 1 && steps >= kMinParallelPhase) {
#pragma omp parallel for schedule(dynamic, 4) num_threads(threads)
        for (std::ptrdiff_t g = g0; g < g1; ++g) {
          Support& support = supports[static_cast<std::size_t>(threadIndex())];
          for (std::size_t t = groupStart[static_cast<std::size_t>(g)]; t < groupStart[static_cast<std::size_t>(g) + 1]; ++t)
            step(order[t], t - first, support);
        }
      } else {
        for (std::size_t t = groupStart[static_cast<std::size_t>(g0)]; t < groupStart[static_cast<std::size_t>(g1)]; ++t)
          step(order[t], t - first, supports[0]);
      }
    }
    logScale_ = logScale;
    if (progress) progress((epoch + static_cast<double>(ends[r]) / n) / epochs, "sgd");
  }
  steps_ += static_cast<std::int64_t>(n);
}

namespace {

// Computes phi(x_i) for the rows of `x` into `phi` (rows(x) x M, single precision): Fourier
// features by a matrix product, Nystrom's phi = N k(x) as the sum of N's columns over the centres
// whose kernel at x is not negligible (a full product would cost O(M^2) per point). Single precision halves SGD's memory traffic over the rows and doubles the SIMD
// width of the cosine / exponential (its rounding, ~1e-7 relative, is far below SGD's own
// noise); the weights stay double, and queries use the exact double features.
// `normalisation` is Nystrom's N in float (empty for Fourier features).
template <int D, typename Rows>
void denseRows(const FeatureMap<D>& features, const Eigen::Ref<const PointSet<D>>& x,
               const Eigen::MatrixXf& normalisation, Rows&& phi) {
  constexpr double kTwoPi = 6.283185307179586;
  if (const auto* rf = dynamic_cast<const RandomFourierFeatures<D>*>(&features)) {
    // omega^T x + b reduced to [-pi, pi] in double, so that the float cosine sees a small and
    // exactly rounded argument.
    Eigen::ArrayXXd arg = (x * rf->omega().transpose()).array();
    arg.rowwise() += rf->phase().transpose().array();
    arg -= kTwoPi * (arg * (1.0 / kTwoPi)).round();
    const float scale = static_cast<float>(std::sqrt(2.0 / rf->size()));
    phi = (scale * arg.template cast<float>().cos()).matrix();
  } else if (const auto* ny = dynamic_cast<const NystromFeatures<D>*>(&features)) {
    // ||x - c||^2 = ||x||^2 + ||c||^2 - 2 x^T c, clamped at 0 against rounding.
    const PointSet<D>& c = ny->centres();
    Eigen::ArrayXXd d2 = (-2.0 * (x * c.transpose())).array();
    d2.colwise() += x.rowwise().squaredNorm().array();
    d2.rowwise() += c.rowwise().squaredNorm().transpose().array();
    const Eigen::ArrayXXd k = (-ny->gamma() * d2.max(0.0)).exp();
    // phi_i = sum_j k_ij N_j over the centres near x_i: a point's kernel is below
    // kNystromRowNeglect at all but the few tens of centres within a few length scales, and the
    // terms left out change phi by less than the rows' single-precision rounding.
    phi.setZero();
    const Eigen::Index m = c.rows();
    for (Eigen::Index i = 0; i < x.rows(); ++i)
      for (Eigen::Index j = 0; j < m; ++j)
        if (k(i, j) > kNystromRowNeglect)
          phi.row(i).noalias() += static_cast<float>(k(i, j)) * normalisation.col(j).transpose();
  } else {
    throw InvalidArgument("HilbertMap: unsupported dense feature map");
  }
}

template <int D>
Eigen::MatrixXf nystromNormalisation(const FeatureMap<D>& features) {
  if (const auto* ny = dynamic_cast<const NystromFeatures<D>*>(&features))
    return ny->normalisation().template cast<float>();
  return {};
}

}  // namespace

template <int D>
void HilbertMap<D>::trainDenseEpoch(const LabelledPoints<D>& data,
                                    const std::vector<std::uint32_t>& order,
                                    const DenseRows* cache, int epoch, int epochs,
                                    const ProgressCallback& progress) {
  // Dense features (Fourier, Nystrom) touch every coordinate at every step. Their rows come from
  // `cache` (all points, computed once per fit by train()) or are computed here per chunk of
  // points (denseRows); the SGD steps stay sequential. L2 shrinkage is folded into a scalar,
  // w = scale * u, so a step costs O(M) without touching every weight twice.
  const Eigen::Index n = data.size();
  const int m = features_->size();
  const Eigen::Index chunk = kDenseChunk;
  const Eigen::MatrixXf normalisation = cache ? Eigen::MatrixXf() : nystromNormalisation<D>(*features_);
  DenseRows phi(cache ? 0 : chunk, m);
  PointSet<D> x(chunk, D);
  Eigen::VectorXd row(m);
  double scale = 1.0;
  Eigen::VectorXd u = weights_;
  for (Eigen::Index s = 0; s < n; s += chunk) {
    const Eigen::Index c = std::min(chunk, n - s);
    if (!cache) {
      for (Eigen::Index i = 0; i < c; ++i) x.row(i) = data.points.row(order[static_cast<size_t>(s + i)]);
      denseRows<D>(*features_, x.topRows(c), normalisation, phi.topRows(c));
    }
    for (Eigen::Index i = 0; i < c; ++i) {
      const std::uint32_t k = order[static_cast<size_t>(s + i)];
      if (cache && s + i + kPrefetchRows < n) {
        // The rows are visited in a random order: fetch one a few steps ahead, as the hardware
        // prefetcher cannot guess it.
        const char* next = reinterpret_cast<const char*>(
            cache->row(order[static_cast<size_t>(s + i + kPrefetchRows)]).data());
        for (Eigen::Index b = 0; b < m * static_cast<Eigen::Index>(sizeof(float)); b += 64)
          __builtin_prefetch(next + b);
      }
      if (cache)
        row = cache->row(k).transpose().cast<double>();
      else
        row = phi.row(i).transpose().cast<double>();
      const double t = static_cast<double>(steps_);
      const double eta =
          options_.learningRate / std::pow(1.0 + t / options_.decaySteps, options_.decayPower);
      const double z = scale * row.dot(u);
      const double g = eta * (sigmoid(z) - data.labels[k]);
      u.noalias() -= (g / scale) * row;
      if (options_.l2 > 0) scale *= 1.0 - eta * options_.l2;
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
}

template <int D>
void HilbertMap<D>::train(const LabelledPoints<D>& data, int epochs,
                          const ProgressCallback& progress) {
  data.validate("training data");
  if (epochs < 0) throw InvalidArgument("HilbertMap::train: epochs must be >= 0");
  const auto n = static_cast<std::size_t>(data.size());
  if (n > UINT32_MAX) throw InvalidArgument("HilbertMap::train: more than 2^32 observations");
  if (epochs == 0 || n == 0) return;
  const bool sparse = features_->kind() == FeatureKind::Sparse;
  std::unique_ptr<SgdSchedule<D>> schedule;
  if (sparse) {
    checkMemory(static_cast<double>(n), 7 * sizeof(std::uint32_t), "SGD schedule");
    auto& f = static_cast<SparseFeatures<D>&>(*features_);
    f.allocate(data.points, kBytesPerFeature,
               "option spacing = " + shortNum(f.spacing()) + " m (sparse features for " +
                   formatCount(static_cast<double>(n)) + " points)");
    growWeights();
    schedule = std::make_unique<SgdSchedule<D>>(f, data.points);
  }
  // Dense rows for all points, once for every epoch, when they fit a quarter of the memory
  // budget (else trainDenseEpoch computes them per chunk in every epoch: the same SGD).
  DenseRows cache;
  const bool cached =
      !sparse && static_cast<double>(n) * features_->size() * sizeof(float) <=
                     0.25 * static_cast<double>(memoryBudget());
  if (cached) {
    const auto rows = static_cast<Eigen::Index>(n);
    cache.resize(rows, features_->size());
    const Eigen::MatrixXf normalisation = nystromNormalisation<D>(*features_);
    const Eigen::Index blocks = (rows + kDenseChunk - 1) / kDenseChunk;
#pragma omp parallel for schedule(dynamic)
    for (Eigen::Index b = 0; b < blocks; ++b) {
      const Eigen::Index s = b * kDenseChunk, c = std::min(kDenseChunk, rows - s);
      denseRows<D>(*features_, data.points.middleRows(s, c), normalisation, cache.middleRows(s, c));
    }
  }
  std::vector<std::uint32_t> order(n);
  for (int e = 0; e < epochs; ++e) {
    std::iota(order.begin(), order.end(), 0u);
    Rng rng(options_.seed ^ mixSeed(static_cast<std::uint64_t>(steps_) + 0x5eedULL));
    shuffle(order.begin(), order.end(), rng);
    if (sparse)
      trainSparseEpoch(data, *schedule, order, e, epochs, progress);
    else
      trainDenseEpoch(data, order, cached ? &cache : nullptr, e, epochs, progress);
  }
  if (sparse) flushRegularisation();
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
  return features_->dot(query(), x, nullptr);
}

template <int D>
double HilbertMap<D>::occupancy(const Point& x) const {
  return sigmoid(features_->dot(query(), x, nullptr));  // Eq. (2)
}

template <int D>
double HilbertMap<D>::occupancy(const Point& x, Point& gradient) const {
  Point dz;
  const double p = sigmoid(features_->dot(query(), x, &dz));
  // Eq. (13). A saturated p (p (1 - p) = 0 in double) is flat: its gradient is 0, also where
  // weights or frequencies so large that dz overflowed would make 0 x inf a NaN (fuzz_map).
  const double spread = p * (1.0 - p);
  if (spread > 0)
    gradient = spread * dz;
  else
    gradient.setZero();
  return p;
}

template <int D>
void HilbertMap<D>::occupancyBatch(const Eigen::Ref<const PointSet<D>>& x,
                                   Eigen::Ref<Eigen::VectorXd> p) const {
  const auto* sparse = dynamic_cast<const SparseFeatures<D>*>(features_.get());
  if (!sparse || p.size() != x.rows()) return OccupancyField<D>::occupancyBatch(x, p);
  const double* w = query().data();
  const Eigen::Index n = x.rows();
#pragma omp parallel if (n > 256)
  {
    typename SparseFeatures<D>::Support s;
#pragma omp for schedule(static)
    for (Eigen::Index i = 0; i < n; ++i) {
      const Point xi = x.row(i).transpose();
      p[i] = sigmoid(sparse->support(xi, s) ? sparse->dot(s, w) : 0.0);  // Eq. (2)
    }
  }
}

template <int D>
void HilbertMap<D>::occupancyBatch(const Eigen::Ref<const PointSet<D>>& x,
                                   Eigen::Ref<Eigen::VectorXd> p,
                                   Eigen::Ref<PointSet<D>> gradient) const {
  const auto* sparse = dynamic_cast<const SparseFeatures<D>*>(features_.get());
  if (!sparse || p.size() != x.rows() || gradient.rows() != x.rows())
    return OccupancyField<D>::occupancyBatch(x, p, gradient);
  const double* w = query().data();
  const Eigen::Index n = x.rows();
#pragma omp parallel if (n > 256)
  {
    typename SparseFeatures<D>::Support s;
#pragma omp for schedule(static)
    for (Eigen::Index i = 0; i < n; ++i) {
      const Point xi = x.row(i).transpose();
      Point dz = Point::Zero();
      const double pi = sigmoid(sparse->support(xi, s) ? sparse->dot(s, w, dz) : 0.0);
      p[i] = pi;
      gradient.row(i) = ((pi * (1.0 - pi)) * dz).transpose();  // Eq. (13)
    }
  }
}

template <int D>
void HilbertMap<D>::setWeights(const Eigen::VectorXd& w) {
  if (w.size() != features_->size())
    throw InvalidArgument("HilbertMap::setWeights: " + std::to_string(w.size()) +
                          " weights for " + std::to_string(features_->size()) + " features");
  if (!w.allFinite()) throw InvalidArgument("HilbertMap::setWeights: non-finite weights");
  weights_ = w;
  logScale_ = 0;
  std::fill(l1Received_.begin(), l1Received_.end(), 0.0);
  l1Total_ = 0;
  refreshQueryWeights();
  this->bumpRevision();
}

template <int D>
std::size_t HilbertMap<D>::memoryBytes() const {
  return static_cast<std::size_t>(weights_.size() + queryWeights_.size()) * sizeof(double) +
         l1Received_.capacity() * sizeof(double) + features_->memoryBytes();
}

template <int D>
MapMemory mapMemory(const HilbertMap<D>& map, const PointSet<D>& points) {
  MapMemory m;
  m.bytes = static_cast<double>(map.memoryBytes());
  const auto* sparse = dynamic_cast<const SparseFeatures<D>*>(&map.features());
  if (!sparse) return m;
  m.blocks = static_cast<std::int64_t>(sparse->blocks().size());
  m.observed = observedMeasure(points, sparse->spacing());
  if (m.observed > 0) m.bytesPerObserved = m.bytes / m.observed;
  const Vec<D> extent = map.bounds().size();
  double nodes = 1;
  for (int i = 0; i < D; ++i) nodes *= std::floor(extent[i] / sparse->spacing()) + 1;
  m.boundingBoxGridBytes = nodes * static_cast<double>(sizeof(double));
  return m;
}

template class HilbertMap<2>;
template class HilbertMap<3>;
template MapMemory mapMemory<2>(const HilbertMap<2>&, const PointSet<2>&);
template MapMemory mapMemory<3>(const HilbertMap<3>&, const PointSet<3>&);

}  // namespace sfgmp
