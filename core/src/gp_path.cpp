/// \file gp_path.cpp
/// \brief Vector-valued GP paths with the recursive model of Algorithm 1 and bounded cost.

#include "sfgmp/gp_path.hpp"

#include "gp_kernel_sums.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace sfgmp {

std::string toString(KernelType type) { return enumName(type); }

KernelType kernelTypeFromString(const std::string& name) {
  return enumFromName<KernelType>(name, "kernel");
}

void PathKernel::validate() const { validateFields(*this); }

void PathKernel::derivatives(double r, double out[5]) const {
  const double l = lengthScale;
  if (type == KernelType::SquaredExponential) {
    const double il2 = 1.0 / (l * l);
    const double e = variance * std::exp(-0.5 * r * r * il2);
    const double r2 = r * r;
    out[0] = e;
    out[1] = -r * il2 * e;
    out[2] = (r2 * il2 - 1.0) * il2 * e;
    out[3] = (3.0 - r2 * il2) * r * il2 * il2 * e;
    out[4] = (3.0 - 6.0 * r2 * il2 + r2 * r2 * il2 * il2) * il2 * il2 * e;
  } else {
    // Matérn 5/2: g(r) = (1 + s + s^2 / 3) e^{-s}, s = a |r|, a = sqrt(5) / l.
    const double a = std::sqrt(5.0) / l;
    const double s = a * std::abs(r);
    const double e = variance * std::exp(-s);
    const double a2 = a * a;
    out[0] = (1.0 + s + s * s / 3.0) * e;
    out[1] = -(a2 * r / 3.0) * (1.0 + s) * e;
    out[2] = -(a2 / 3.0) * (1.0 + s - s * s) * e;
    out[3] = (a2 * a2 * r / 3.0) * (3.0 - s) * e;
    out[4] = (a2 * a2 / 3.0) * (3.0 - 5.0 * s + s * s) * e;
  }
}

double PathKernel::operator()(double t, double s) const {
  double g[5];
  derivatives(t - s, g);
  return g[0];
}

template <int D>
void GPPathOptions<D>::validate() const {
  validateFields(*this);
  if ((coregionalisation - coregionalisation.transpose()).cwiseAbs().maxCoeff() >
      1e-12 * std::max(1.0, coregionalisation.cwiseAbs().maxCoeff()))
    throw InvalidArgument("coregionalisation B must be symmetric");
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, D, D>> eig(coregionalisation);
  if (!(eig.eigenvalues().minCoeff() > 0)) {
    std::ostringstream msg;
    msg << "coregionalisation B must be positive definite (eigenvalues "
        << eig.eigenvalues().transpose() << ")";
    throw InvalidArgument(msg.str());
  }
  if (resolvedMaxTerms() <= resolvedSupportSize())
    throw InvalidArgument("maxTerms (" + std::to_string(maxTerms) +
                          ") must exceed the support size (" +
                          std::to_string(resolvedSupportSize()) + ")");
}

template <int D>
int GPPathOptions<D>::resolvedSupportSize() const {
  if (supportSize > 0) return supportSize;
  const double perLength = kernel.type == KernelType::Matern52 ? 16.0 : 4.0;
  const double n = std::ceil(perLength / std::max(kernel.lengthScale, 1e-3)) + 1.0;
  return static_cast<int>(std::min(n, 4001.0));
}

template <int D>
int GPPathOptions<D>::resolvedMaxTerms() const {
  if (maxTerms > 0) return maxTerms;
  return std::max(200, 2 * resolvedSupportSize());
}

// --- GPPath ------------------------------------------------------------------------------------

template <int D>
GPPath<D>::GPPath() : GPPath(Point::Zero(), Point::Zero(), GPPathOptions<D>{}) {}

template <int D>
GPPath<D>::GPPath(const Point& start, const Point& goal, const GPPathOptions<D>& options)
    : options_(options), start_(start), goal_(goal) {
  options_.validate();
  if (!start.allFinite() || !goal.allFinite())
    throw InvalidArgument("GPPath: start and goal must be finite");
  initSupport();
}

template <int D>
GPPath<D> GPPath<D>::withPriorMean(const GPPath& prior, const GPPathOptions<D>& options) {
  GPPath path(prior(0.0), prior(1.0), options);
  path.prior_ = std::make_shared<const GPPath>(prior);
  return path;
}

template <int D>
GPPath<D> GPPath<D>::fromPolyline(const PointSet<D>& polyline, const GPPathOptions<D>& options,
                                  double noise) {
  if (polyline.rows() < 2)
    throw InvalidArgument("GPPath::fromPolyline: the polyline needs at least 2 points, got " +
                          std::to_string(polyline.rows()));
  if (!polyline.allFinite())
    throw InvalidArgument("GPPath::fromPolyline: the polyline has non-finite coordinates");
  if (!(noise > 0) || !std::isfinite(noise))
    throw InvalidArgument("GPPath::fromPolyline: noise must be positive, got " +
                          std::to_string(noise));
  const Eigen::Index n = polyline.rows();
  std::vector<double> cum(static_cast<std::size_t>(n), 0.0);
  for (Eigen::Index i = 1; i < n; ++i)
    cum[static_cast<std::size_t>(i)] =
        cum[static_cast<std::size_t>(i - 1)] + (polyline.row(i) - polyline.row(i - 1)).norm();
  const double total = cum.back();
  if (!(total > 0)) throw InvalidArgument("GPPath::fromPolyline: the polyline has zero length");

  GPPath path(polyline.row(0).transpose(), polyline.row(n - 1).transpose(), options);
  // Observations uniform in normalised arc length, spacing <= lengthScale / 4 (at most 401),
  // so that straight segments between distant vertices stay straight; vertices are kept when
  // there are few of them. Ends nearly noiseless.
  const int m = std::clamp(
      static_cast<int>(std::ceil(4.0 / options.kernel.lengthScale)) + 1, 2, 401);
  std::vector<PathObservation<D>> obs;
  obs.reserve(static_cast<std::size_t>(m));
  Eigen::Index seg = 0;
  for (int k = 0; k < m; ++k) {
    const double s = static_cast<double>(k) / (m - 1);
    const double target = s * total;
    while (seg + 2 < n && cum[static_cast<std::size_t>(seg + 1)] < target) ++seg;
    const double a = cum[static_cast<std::size_t>(seg)];
    const double b = cum[static_cast<std::size_t>(seg + 1)];
    const double f = b > a ? std::clamp((target - a) / (b - a), 0.0, 1.0) : 0.0;
    PathObservation<D> o;
    o.t = s;
    o.value = ((1.0 - f) * polyline.row(seg) + f * polyline.row(seg + 1)).transpose();
    o.noise = (k == 0 || k == m - 1) ? 1e-10 : noise;
    obs.push_back(o);
  }
  path.condition(obs);
  return path;
}

template <int D>
void GPPath<D>::initSupport() {
  Eigen::SelfAdjointEigenSolver<Matrix> eig(options_.coregionalisation);
  eigenvectors_ = eig.eigenvectors();
  eigenvalues_ = eig.eigenvalues();
  const int g = options_.resolvedSupportSize();
  support_.resize(static_cast<std::size_t>(g));
  for (int i = 0; i < g; ++i)
    support_[static_cast<std::size_t>(i)] = static_cast<double>(i) / (g - 1);
  const int q = 4 * (g - 1) + 1;
  checkTimes_.resize(q);
  for (int i = 0; i < q; ++i) checkTimes_[i] = static_cast<double>(i) / (q - 1);
  checkBasis_.resize(q, g);
  for (int i = 0; i < q; ++i)
    for (int j = 0; j < g; ++j)
      checkBasis_(i, j) = options_.kernel(checkTimes_[i], support_[static_cast<std::size_t>(j)]);
  // Least squares by QR of the augmented system [Phi; sqrt(ridge) I] (the normal equations
  // would square Phi's condition number, which is large for support spacing < lengthScale).
  const double ridge = options_.compactionRidge * checkBasis_.squaredNorm() / g;
  Eigen::MatrixXd augmented(q + g, g);
  augmented.topRows(q) = checkBasis_;
  augmented.bottomRows(g) = std::sqrt(ridge) * Eigen::MatrixXd::Identity(g, g);
  compactionFactor_.compute(augmented);
}

template <int D>
void GPPath<D>::baseEvaluate(double t, Point* value, Point* d1, Point* d2) const {
  if (prior_) {
    prior_->evaluate(t, value, d1, d2);
    return;
  }
  if (value) *value = start_ + t * (goal_ - start_);
  if (d1) *d1 = goal_ - start_;
  if (d2) d2->setZero();
}

template <int D>
void GPPath<D>::pushTerm(double time, bool slope, const Point& beta) {
  times_.push_back(time);
  slope_.push_back(slope ? 1.0 : 0.0);
  for (int d = 0; d < D; ++d) beta_.push_back(beta[d]);
  if (slope) ++slopeTerms_;
}

template <int D>
void GPPath<D>::addTerms(double t, int first, Point* value, Point* d1, Point* d2) const {
  // Terms in chunks of C on the stack: vectorised exp, no allocation, thread-safe.
  constexpr int C = 32;
  using Chunk = Eigen::Array<double, C, 1>;
  const int n = numTerms();
  const bool derivs = d1 != nullptr || d2 != nullptr;
  const bool slopes = slopeTerms_ > 0;
  const PathKernel& k = options_.kernel;
  const double l = k.lengthScale;
  if (k.type == KernelType::SquaredExponential && !slopes) {
    // The common case (value terms of the default kernel): the vectorised sums.
    if (first < n)
      detail::seTermSums(D, t, times_.data() + first, beta_.data() + D * first, n - first,
                         1.0 / (l * l), k.variance, value ? value->data() : nullptr,
                         d1 ? d1->data() : nullptr, d2 ? d2->data() : nullptr);
    return;
  }
  for (int j0 = first; j0 < n; j0 += C) {
    const int m = std::min(C, n - j0);
    Chunk r, g0, g1, g2, g3;
    r.head(m) = t - Eigen::Map<const Eigen::ArrayXd>(times_.data() + j0, m);
    if (k.type == KernelType::SquaredExponential) {
      const double il2 = 1.0 / (l * l);
      g0.head(m) = k.variance * (-0.5 * il2 * r.head(m).square()).exp();
      if (derivs || slopes) {
        g1.head(m) = -il2 * r.head(m) * g0.head(m);
        g2.head(m) = il2 * (il2 * r.head(m).square() - 1.0) * g0.head(m);
        if (slopes)
          g3.head(m) = il2 * il2 * (3.0 - il2 * r.head(m).square()) * r.head(m) * g0.head(m);
      }
    } else {
      const double a = std::sqrt(5.0) / l;
      const double a2 = a * a;
      Chunk sv, e;
      sv.head(m) = a * r.head(m).abs();
      e.head(m) = k.variance * (-sv.head(m)).exp();
      g0.head(m) = (1.0 + sv.head(m) + sv.head(m).square() / 3.0) * e.head(m);
      if (derivs || slopes) {
        g1.head(m) = -(a2 / 3.0) * r.head(m) * (1.0 + sv.head(m)) * e.head(m);
        g2.head(m) = -(a2 / 3.0) * (1.0 + sv.head(m) - sv.head(m).square()) * e.head(m);
        if (slopes) g3.head(m) = (a2 * a2 / 3.0) * r.head(m) * (3.0 - sv.head(m)) * e.head(m);
      }
    }
    // Value term k(t, s): (g, g', g''); slope term dk(t, s)/ds = -g'(t - s): (-g', -g'', -g''').
    if (slopes) {
      const Eigen::Map<const Eigen::ArrayXd> s(slope_.data() + j0, m);
      Chunk w0, w1, w2;
      w0.head(m) = g0.head(m) - s * (g0.head(m) + g1.head(m));
      w1.head(m) = g1.head(m) - s * (g1.head(m) + g2.head(m));
      w2.head(m) = g2.head(m) - s * (g2.head(m) + g3.head(m));
      g0.head(m) = w0.head(m);
      g1.head(m) = w1.head(m);
      g2.head(m) = w2.head(m);
    }
    const Eigen::Map<const Eigen::Matrix<double, D, Eigen::Dynamic>> b(beta_.data() + D * j0, D,
                                                                        m);
    if (value) value->noalias() += b * g0.head(m).matrix();
    if (d1) d1->noalias() += b * g1.head(m).matrix();
    if (d2) d2->noalias() += b * g2.head(m).matrix();
  }
}

template <int D>
void GPPath<D>::evaluate(double t, Point* value, Point* d1, Point* d2) const {
  baseEvaluate(t, value, d1, d2);
  addTerms(t, 0, value, d1, d2);
}

template <int D>
typename GPPath<D>::Point GPPath<D>::operator()(double t) const {
  Point v;
  evaluate(t, &v);
  return v;
}

template <int D>
void GPPath<D>::evaluateBatch(const Eigen::Ref<const Eigen::VectorXd>& t,
                              Eigen::Ref<PointSet<D>> value) const {
  if (value.rows() != t.size())
    throw InvalidArgument("GPPath::evaluateBatch: output has " + std::to_string(value.rows()) +
                          " rows for " + std::to_string(t.size()) + " times");
  for (Eigen::Index i = 0; i < t.size(); ++i) {
    Point v;
    evaluate(t[i], &v);
    value.row(i) = v.transpose();
  }
}

template <int D>
void GPPath<D>::evaluateBatch(const Eigen::Ref<const Eigen::VectorXd>& t,
                              Eigen::Ref<PointSet<D>> value, Eigen::Ref<PointSet<D>> d1,
                              Eigen::Ref<PointSet<D>> d2) const {
  if (value.rows() != t.size() || d1.rows() != t.size() || d2.rows() != t.size())
    throw InvalidArgument("GPPath::evaluateBatch: outputs must have " +
                          std::to_string(t.size()) + " rows");
  for (Eigen::Index i = 0; i < t.size(); ++i) {
    Point v, a, b;
    evaluate(t[i], &v, &a, &b);
    value.row(i) = v.transpose();
    d1.row(i) = a.transpose();
    d2.row(i) = b.transpose();
  }
}

template <int D>
void GPPath<D>::accumulateTerms(const Eigen::Ref<const Eigen::VectorXd>& t, int firstTerm,
                                Eigen::Ref<PointSet<D>> value, PointSet<D>* d1,
                                PointSet<D>* d2) const {
  if (firstTerm < 0 || firstTerm > numTerms())
    throw InvalidArgument("GPPath::accumulateTerms: firstTerm " + std::to_string(firstTerm) +
                          " outside [0, " + std::to_string(numTerms()) + "]");
  if (value.rows() != t.size() || (d1 && d1->rows() != t.size()) ||
      (d2 && d2->rows() != t.size()))
    throw InvalidArgument("GPPath::accumulateTerms: outputs must have " +
                          std::to_string(t.size()) + " rows");
  for (Eigen::Index i = 0; i < t.size(); ++i) {
    Point v = Point::Zero(), a = Point::Zero(), b = Point::Zero();
    addTerms(t[i], firstTerm, &v, d1 ? &a : nullptr, d2 ? &b : nullptr);
    value.row(i) += v.transpose();
    if (d1) d1->row(i) += a.transpose();
    if (d2) d2->row(i) += b.transpose();
  }
}

template <int D>
PointSet<D> GPPath<D>::polyline(int n) const {
  if (n < 2) throw InvalidArgument("GPPath::polyline: n must be >= 2, got " + std::to_string(n));
  Eigen::VectorXd t = Eigen::VectorXd::LinSpaced(n, 0.0, 1.0);
  PointSet<D> out(n, D);
  evaluateBatch(t, out);
  return out;
}

template <int D>
double GPPath<D>::dynamicsCost(int n) const {
  if (n < 2) throw InvalidArgument("GPPath::dynamicsCost: n must be >= 2");
  double sum = 0;
  const double h = 1.0 / (n - 1);
  for (int i = 0; i < n; ++i) {
    Point d1;
    evaluate(i * h, nullptr, &d1);
    const double w = (i == 0 || i == n - 1) ? 0.5 : 1.0;
    sum += w * d1.squaredNorm();
  }
  return 0.5 * sum * h;  // Eq. (6)
}

template <int D>
double GPPath<D>::length(int n) const {
  if (n < 2) throw InvalidArgument("GPPath::length: n must be >= 2");
  double len = 0;
  Point prev = (*this)(0.0);
  for (int i = 1; i < n; ++i) {
    const Point cur = (*this)(static_cast<double>(i) / (n - 1));
    len += (cur - prev).norm();
    prev = cur;
  }
  return len;
}

template <int D>
void GPPath<D>::compact() {
  const Eigen::Index q = checkTimes_.size();
  const int g = static_cast<int>(support_.size());
  // The terms' sum on the check grid, R (q x D): the leading terms from the previous
  // compaction are cached (Phi C), only the terms added since are evaluated.
  PointSet<D> r = cachedTerms_ > 0 ? compactedCheck_ : PointSet<D>::Zero(q, D);
  accumulateTerms(checkTimes_, cachedTerms_, r);
  // Least squares onto value terms at the support times: (Phi^T Phi + ridge) C = Phi^T R.
  Eigen::Matrix<double, Eigen::Dynamic, D> rhs =
      Eigen::Matrix<double, Eigen::Dynamic, D>::Zero(q + g, D);
  rhs.topRows(q) = r;
  const Eigen::Matrix<double, Eigen::Dynamic, D> c = compactionFactor_.solve(rhs);
  const double err = (r - checkBasis_ * c).rowwise().norm().maxCoeff();
  times_.clear();
  slope_.clear();
  beta_.clear();
  slopeTerms_ = 0;
  for (int j = 0; j < g; ++j)
    pushTerm(support_[static_cast<std::size_t>(j)], false, c.row(j).transpose());
  compactedCheck_ = checkBasis_ * c;
  cachedTerms_ = g;
  ++compactions_;
  lastCompactionError_ = err;
  maxCompactionError_ = std::max(maxCompactionError_, err);
}

template <int D>
void GPPath<D>::condition(const std::vector<PathObservation<D>>& observations) {
  conditionImpl(observations, nullptr);
}

template <int D>
void GPPath<D>::condition(const std::vector<PathObservation<D>>& observations,
                          const std::vector<Point>& priorAtObservations) {
  if (priorAtObservations.size() != observations.size())
    throw InvalidArgument("GPPath::condition: " + std::to_string(priorAtObservations.size()) +
                          " prior values for " + std::to_string(observations.size()) +
                          " observations");
  conditionImpl(observations, &priorAtObservations);
}

template <int D>
void GPPath<D>::conditionImpl(const std::vector<PathObservation<D>>& observations,
                              const std::vector<Point>* prior) {
  const int m = static_cast<int>(observations.size());
  if (m == 0) return;
  for (int i = 0; i < m; ++i) {
    const auto& o = observations[static_cast<std::size_t>(i)];
    if (!(o.t >= 0.0 && o.t <= 1.0))
      throw InvalidArgument("GPPath::condition: observation " + std::to_string(i) +
                            " has t = " + std::to_string(o.t) + " outside [0, 1]");
    if (!o.value.allFinite())
      throw InvalidArgument("GPPath::condition: observation " + std::to_string(i) +
                            " has a non-finite value");
    if (!(o.noise >= 0) || !std::isfinite(o.noise))
      throw InvalidArgument("GPPath::condition: observation " + std::to_string(i) +
                            " has noise " + std::to_string(o.noise));
  }
  if (numTerms() + m > options_.resolvedMaxTerms()) {
    compact();
    prior = nullptr;  // the mean moved by up to the compaction error
  }

  // Residuals y_i - mu(t_i) (or y_i - mu'(t_i)) in B's eigenbasis (rows: observations).
  // All scratch is grow-only: repeated conditioning does not allocate.
  if (residual_.rows() < m) residual_.resize(m, D);
  for (int i = 0; i < m; ++i) {
    const auto& o = observations[static_cast<std::size_t>(i)];
    Point mu;
    if (prior)
      mu = (*prior)[static_cast<std::size_t>(i)];
    else if (o.derivative)
      evaluate(o.t, nullptr, &mu);
    else
      evaluate(o.t, &mu);
    residual_.row(i) = (eigenvectors_.transpose() * (o.value - mu)).transpose();
  }
  lastTimes_.resize(static_cast<std::size_t>(m));
  lastSlope_.resize(static_cast<std::size_t>(m));
  lastNoise_.resize(static_cast<std::size_t>(m));
  for (int i = 0; i < m; ++i) {
    const auto& o = observations[static_cast<std::size_t>(i)];
    lastTimes_[static_cast<std::size_t>(i)] = o.t;
    lastSlope_[static_cast<std::size_t>(i)] = o.derivative ? 1 : 0;
    lastNoise_[static_cast<std::size_t>(i)] = o.noise;
  }
  // Eq. (10) per eigen-output d: alpha_d = (lambda_d G + N)^{-1} r_d; the mean gains
  // sum_i kappa_i(t) Q diag(lambda) alpha_i.
  if (alpha_.rows() < m) alpha_.resize(m, D);
  const double jitter = 1e-12 * options_.kernel.variance;  // keeps repeated noiseless obs. PD
  if (m == 1) {
    double g[5];
    options_.kernel.derivatives(0.0, g);
    const double c = observations[0].derivative ? -g[2] : g[0];
    for (int d = 0; d < D; ++d)
      alpha_(0, d) = residual_(0, d) /
                     (eigenvalues_[d] * (c + jitter) + observations[0].noise);
  } else {
    if (gram_.rows() < m) {
      gram_.resize(m, m);
      work_.resize(m, m);
    }
    fillGram(lastTimes_.data(), lastSlope_.data(), m, gram_);
    for (int d = 0; d < D; ++d) {
      auto a = work_.topLeftCorner(m, m);
      a = eigenvalues_[d] * gram_.topLeftCorner(m, m);
      for (int i = 0; i < m; ++i)
        a(i, i) += observations[static_cast<std::size_t>(i)].noise + eigenvalues_[d] * jitter;
      Eigen::Ref<Eigen::MatrixXd> ref(a);
      Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>> llt(ref);
      if (llt.info() != Eigen::Success)
        throw InvalidArgument("GPPath::condition: observation covariance is not positive definite");
      auto x = alpha_.col(d).head(m);
      x = residual_.col(d).head(m);
      llt.solveInPlace(x);
    }
  }
  for (int i = 0; i < m; ++i) {
    const auto& o = observations[static_cast<std::size_t>(i)];
    pushTerm(o.t, o.derivative,
             eigenvectors_ * (eigenvalues_.cwiseProduct(alpha_.row(i).transpose())));
  }
}

template <int D>
void GPPath<D>::fillGram(const double* times, const std::uint8_t* slope, int m,
                         Eigen::MatrixXd& gram) const {
  // Scalar Gram matrix of the observations (value / derivative cross-covariances).
  double g[5];
  for (int i = 0; i < m; ++i)
    for (int j = 0; j <= i; ++j) {
      options_.kernel.derivatives(times[i] - times[j], g);
      double c;
      if (!slope[i] && !slope[j]) c = g[0];
      else if (slope[i] && !slope[j]) c = g[1];   // cov(xi'(a), xi(b)) = g'(a - b)
      else if (!slope[i] && slope[j]) c = -g[1];  // cov(xi(a), xi'(b)) = -g'(a - b)
      else c = -g[2];                             // cov(xi'(a), xi'(b)) = -g''(a - b)
      gram(i, j) = c;
      gram(j, i) = c;
    }
}

template <int D>
typename GPPath<D>::Matrix GPPath<D>::variance(double t) const {
  double g[5];
  options_.kernel.derivatives(0.0, g);
  const double prior = g[0];
  Point diag;
  const int m = static_cast<int>(lastTimes_.size());
  Eigen::VectorXd kappa(m);
  for (int i = 0; i < m; ++i) {
    options_.kernel.derivatives(t - lastTimes_[static_cast<std::size_t>(i)], g);
    kappa[i] = lastSlope_[static_cast<std::size_t>(i)] ? -g[1] : g[0];
  }
  Eigen::MatrixXd gram(m, m);
  fillGram(lastTimes_.data(), lastSlope_.data(), m, gram);
  const double jitter = 1e-12 * options_.kernel.variance;
  for (int d = 0; d < D; ++d) {
    const double l = eigenvalues_[d];
    double reduce = 0;
    if (m > 0) {
      Eigen::MatrixXd a = l * gram;
      for (int i = 0; i < m; ++i) a(i, i) += lastNoise_[static_cast<std::size_t>(i)] + l * jitter;
      reduce = l * l * kappa.dot(a.llt().solve(kappa));
    }
    diag[d] = std::max(0.0, l * prior - reduce);
  }
  return eigenvectors_ * diag.asDiagonal() * eigenvectors_.transpose();
}

template struct GPPathOptions<2>;
template struct GPPathOptions<3>;
template class GPPath<2>;
template class GPPath<3>;

}  // namespace sfgmp
