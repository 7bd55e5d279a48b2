/// \file nystrom_features.cpp
/// \brief Nystrom features phi(x) = K_mm^{-1/2} k_m(x); inducing points by k-means, on a grid, as
/// a uniform sample, by greedy reduction of the Nystrom error, or by a supervised forward fit.

#include "sfgmp/nystrom_features.hpp"

#include "feature_checks.hpp"
#include "sfgmp/block_index.hpp"
#include "sfgmp/memory_budget.hpp"
#include "sfgmp/random.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace sfgmp {
namespace {

// Smola & Schoelkopf's sparse greedy matrix approximation (see chooseCentres): indices into
// `sample` of the M points picked, in order. R is the residual kernel matrix over the sample
// (symmetric, column-major); score[c] = ||R e_c||^2, the Nystrom error that picking c removes
// times R_cc. Picking p with l = R e_p / sqrt(R_pp) deflates R <- R - l l^T, and changes
// ||R e_c||^2 by -2 l_c (R l)_c + l_c^2 ||l||^2, which is 0 where l_c = 0: a step touches only
// the rows and columns where l is non-zero (entries below `neglect` count as 0), near p.
template <int D>
std::vector<Eigen::Index> greedyCentres(const PointSet<D>& sample, int components, double gamma,
                                        double neglect) {
  const Eigen::Index n = sample.rows();
  // Pairs farther apart than this have k < neglect.
  const double reach2 = std::log(1.0 / neglect) / gamma;
  Eigen::MatrixXd r = Eigen::MatrixXd::Zero(n, n);
#pragma omp parallel for schedule(dynamic, 64)
  for (Eigen::Index b = 0; b < n; ++b)
    for (Eigen::Index a = b; a < n; ++a) {
      const double d2 = (sample.row(a) - sample.row(b)).squaredNorm();
      if (d2 < reach2) r(a, b) = r(b, a) = std::exp(-gamma * d2);
    }
  Eigen::VectorXd score = r.colwise().squaredNorm().transpose();
  std::vector<char> chosen(static_cast<size_t>(n), 0);
  std::vector<Eigen::Index> picked, support;
  std::vector<double> l, rl;
  picked.reserve(static_cast<size_t>(components));
  while (static_cast<int>(picked.size()) < components) {
    Eigen::Index p = -1;
    double best = -1;
    for (Eigen::Index c = 0; c < n; ++c) {
      const double d = r(c, c);
      if (chosen[static_cast<size_t>(c)] || d <= neglect) continue;
      const double v = std::max(score[c], 0.0) / d;
      if (v > best) {
        best = v;
        p = c;
      }
    }
    if (p < 0) break;  // every remaining point is (numerically) spanned by those picked
    chosen[static_cast<size_t>(p)] = 1;
    picked.push_back(p);
    const double inv = 1.0 / std::sqrt(r(p, p));
    support.clear();
    l.clear();
    for (Eigen::Index i = 0; i < n; ++i)
      if (std::abs(r(i, p)) > neglect) {
        support.push_back(i);
        l.push_back(r(i, p) * inv);
      }
    const auto s = static_cast<std::ptrdiff_t>(support.size());
    double ll = 0;
    for (double v : l) ll += v * v;
    rl.assign(support.size(), 0.0);
    for (std::ptrdiff_t b = 0; b < s; ++b) {
      const double* col = r.col(support[static_cast<size_t>(b)]).data();
      double acc = 0;
      for (std::ptrdiff_t a = 0; a < s; ++a)
        acc += col[support[static_cast<size_t>(a)]] * l[static_cast<size_t>(a)];
      rl[static_cast<size_t>(b)] = acc;
    }
    for (std::ptrdiff_t b = 0; b < s; ++b) {
      const Eigen::Index c = support[static_cast<size_t>(b)];
      const double lc = l[static_cast<size_t>(b)];
      score[c] += lc * (lc * ll - 2.0 * rl[static_cast<size_t>(b)]);
      double* col = r.col(c).data();
      for (std::ptrdiff_t a = 0; a < s; ++a)
        col[support[static_cast<size_t>(a)]] -= l[static_cast<size_t>(a)] * lc;
    }
  }
  // Fewer points with a residual than M: the rest in sample order.
  for (Eigen::Index c = 0; c < n && static_cast<int>(picked.size()) < components; ++c)
    if (!chosen[static_cast<size_t>(c)]) {
      chosen[static_cast<size_t>(c)] = 1;
      picked.push_back(c);
    }
  return picked;
}

// Supervised selection's candidates: the first max(4 M, n / 15) of a sample of n points.
Eigen::Index supervisedCandidates(Eigen::Index n, int components) {
  return std::min<Eigen::Index>(n, std::max<Eigen::Index>(4 * Eigen::Index{components}, n / 15));
}

// A loss with its first two derivatives at one point.
struct LossAt {
  double loss = 0, gradient = 0, curvature = 0;
};

// Adds the logistic loss log(1 + e^z) - y z of logit z for label y to `at`, with its derivatives
// (sigmoid(z) - y) dz and sigmoid(z) (1 - sigmoid(z)) dz^2 along a direction with dz/db = dz:
// one exponential, no overflow.
inline void addLogistic(double z, int y, double dz, LossAt& at) {
  const double e = std::exp(-std::abs(z));
  const double q = z >= 0 ? 1.0 / (1.0 + e) : e / (1.0 + e);
  at.loss += std::max(z, 0.0) + std::log1p(e) - y * z;
  at.gradient += (q - y) * dz;
  at.curvature += q * (1.0 - q) * dz * dz;
}

// The minimiser over b of a convex loss(b), by Newton steps from b = 0, each halved until the
// loss does not rise (at most 20 steps; stops when a step is below 1e-6 of max(1, |b|)).
// `loss(b)` returns a LossAt; `ridge` keeps a flat curvature's step finite.
template <class Loss>
double lineSearch(const Loss& loss, double ridge) {
  double b = 0;
  LossAt at = loss(0.0);
  for (int it = 0; it < 20; ++it) {
    double step = -at.gradient / (at.curvature + ridge);
    LossAt next;
    while (std::abs(step) > 1e-12 && !((next = loss(b + step)).loss <= at.loss)) step *= 0.5;
    if (!(std::abs(step) > 1e-12)) break;
    b += step;
    at = next;
    if (std::abs(step) < 1e-6 * std::max(1.0, std::abs(b))) break;
  }
  return b;
}

// Supervised selection (see chooseCentres): indices into the first `candidates` points of `sample`
// of the M centres picked, in order. A forward stagewise fit of the logistic loss over the sample
// with one RBF k(., c) per step (Zhu & Hastie's import vector selection, with a line search along
// the new kernel in place of a full refit, as in Friedman's gradient boosting): with the sample's
// logits f, residuals r = y - sigmoid(f) and Newton weights w = sigmoid(f) (1 - sigmoid(f)),
// candidate c's gradient is g_c = sum_d r_d k_cd and its curvature h_c = sum_d w_d k_cd^2. Adding
// beta k(., c) lowers the loss by about g_c^2 / (2 h_c) (at beta = g_c / h_c): the best c is
// taken, f moves by the beta that minimises the loss along k(., c), and the candidates that
// share a sample point with c have their sums moved by the changes there. Kernel values below `neglect`
// count as 0 (the sums run over the points within reach, found through a grid of cells of that
// reach; neglect = 0 keeps every pair). The candidates are the first
// supervisedCandidates(n, M) points of the sample's first n, n the whole sample unless the
// candidates would reach more than `maxPairs` sample points in all (dense data): then n shrinks
// until they do not (the sample is in random order, so its head is a smaller sample).
template <int D>
std::vector<Eigen::Index> supervisedCentres(const PointSet<D>& sample, const Eigen::VectorXi& labels,
                                            int components, double gamma, double neglect,
                                            double maxPairs) {
  Eigen::Index n = sample.rows(), candidates = 0;
  const double reach2 = neglect > 0 ? std::log(1.0 / neglect) / gamma
                                    : std::numeric_limits<double>::infinity();
  // The sample sorted by grid cell (cells of side `reach`; a single cell when every pair counts).
  const Vec<D> lo = sample.colwise().minCoeff().transpose();
  const double side = std::isfinite(reach2) ? std::sqrt(reach2) : 0.0;
  using Cells = BlockIndex<D>;
  auto cellOf = [&](Eigen::Index i) {
    typename Cells::Coords c = Cells::Coords::Zero();
    if (side > 0)
      for (int a = 0; a < D; ++a)
        c[a] = static_cast<int>(std::floor((sample(i, a) - lo[a]) / side));
    if (!Cells::inRange(c))
      throw InvalidArgument("nystrom features: the data span more than 2^20 kernel reaches");
    return c;
  };
  // The sample's first n points by cell: cell slots from BlockIndex, each slot's points in
  // increasing index order (cellPoints[cellStart[s] .. cellStart[s + 1])).
  Cells cells;
  std::vector<std::size_t> cellStart;
  std::vector<Eigen::Index> cellPoints;
  auto indexCells = [&] {
    cells = Cells();
    std::vector<int> slotOf(static_cast<size_t>(n));
    for (Eigen::Index i = 0; i < n; ++i) {
      const std::uint64_t k = Cells::pack(cellOf(i));
      int s = cells.find(k);
      if (s < 0) cells.insert(k, s = static_cast<int>(cells.size()));
      slotOf[static_cast<size_t>(i)] = s;
    }
    cellStart.assign(cells.size() + 1, 0);
    for (int s : slotOf) ++cellStart[static_cast<size_t>(s) + 1];
    for (std::size_t s = 0; s < cells.size(); ++s) cellStart[s + 1] += cellStart[s];
    cellPoints.resize(static_cast<size_t>(n));
    std::vector<std::size_t> fill(cellStart.begin(), cellStart.end() - 1);
    for (Eigen::Index i = 0; i < n; ++i) cellPoints[fill[static_cast<size_t>(slotOf[static_cast<size_t>(i)])]++] = i;
  };
  // Sample points within reach of candidate c, cell by cell (a fixed order).
  auto within = [&](Eigen::Index c, std::vector<Eigen::Index>& out) {
    out.clear();
    const typename Cells::Coords home = cellOf(c);
    const int around = side > 0 ? static_cast<int>(std::pow(3, D)) : 1;
    for (int j = 0; j < around; ++j) {
      typename Cells::Coords q = home;
      for (int a = 0, r = j; a < D && side > 0; ++a, r /= 3) q[a] += r % 3 - 1;
      const int s = cells.find(Cells::pack(q));
      if (s < 0) continue;
      for (std::size_t e = cellStart[static_cast<size_t>(s)]; e < cellStart[static_cast<size_t>(s) + 1]; ++e)
        if ((sample.row(cellPoints[e]) - sample.row(c)).squaredNorm() < reach2) out.push_back(cellPoints[e]);
    }
  };
  // Candidate -> sample points (CSR with kernel values), counted first to bound the pairs and
  // to check the budget.
  std::vector<std::size_t> start;
  for (;;) {
    candidates = supervisedCandidates(n, components);
    indexCells();
    start.assign(static_cast<size_t>(candidates) + 1, 0);
#pragma omp parallel
    {
      std::vector<Eigen::Index> near;
#pragma omp for schedule(dynamic, 16)
      for (Eigen::Index c = 0; c < candidates; ++c) {
        within(c, near);
        start[static_cast<size_t>(c) + 1] = near.size();
      }
    }
    for (Eigen::Index c = 0; c < candidates; ++c)
      start[static_cast<size_t>(c) + 1] += start[static_cast<size_t>(c)];
    const auto found = static_cast<double>(start.back());
    if (found <= maxPairs || n <= components) break;
    // Pairs grow as n^2 (candidates and their neighbours both scale with n).
    n = std::max<Eigen::Index>(components, static_cast<Eigen::Index>(0.95 * n * std::sqrt(maxPairs / found)));
  }
  const std::size_t pairs = start.back();
  checkMemory(static_cast<double>(pairs), sizeof(std::int32_t) + sizeof(Eigen::Index) + 2 * sizeof(double),
              "nystrom features: supervised centres, " + std::to_string(candidates) +
                  " candidates x their neighbours among " + std::to_string(n) +
                  " samples (option maxSamples)");
  std::vector<Eigen::Index> point(pairs);
  std::vector<double> kern(pairs);
#pragma omp parallel
  {
    std::vector<Eigen::Index> near;
#pragma omp for schedule(dynamic, 16)
    for (Eigen::Index c = 0; c < candidates; ++c) {
      within(c, near);
      std::size_t e = start[static_cast<size_t>(c)];
      for (Eigen::Index d : near) {
        point[e] = d;
        kern[e++] = std::exp(-gamma * (sample.row(d) - sample.row(c)).squaredNorm());
      }
    }
  }
  // Sample point -> candidates that reach it, with the kernel values (the transpose, in
  // increasing candidate order).
  std::vector<std::size_t> tstart(static_cast<size_t>(n) + 1, 0);
  for (std::size_t e = 0; e < pairs; ++e) ++tstart[static_cast<size_t>(point[e]) + 1];
  for (Eigen::Index d = 0; d < n; ++d) tstart[static_cast<size_t>(d) + 1] += tstart[static_cast<size_t>(d)];
  std::vector<std::int32_t> tcand(pairs);
  std::vector<double> tkern(pairs);
  {
    std::vector<std::size_t> fill(tstart.begin(), tstart.end() - 1);
    for (Eigen::Index c = 0; c < candidates; ++c)
      for (std::size_t e = start[static_cast<size_t>(c)]; e < start[static_cast<size_t>(c) + 1]; ++e) {
        const std::size_t t = fill[static_cast<size_t>(point[e])]++;
        tcand[t] = static_cast<std::int32_t>(c);
        tkern[t] = kern[e];
      }
  }
  // The fit starts from the sample's base rate (kept off 0 and 1).
  const double rate = std::clamp(labels.cast<double>().mean(), 1e-3, 1.0 - 1e-3);
  Eigen::VectorXd f = Eigen::VectorXd::Constant(n, std::log(rate / (1.0 - rate)));
  Eigen::VectorXd r(n), w(n);
  auto refresh = [&](Eigen::Index d) {
    const double p = 1.0 / (1.0 + std::exp(-f[d]));
    r[d] = labels[d] - p;
    w[d] = p * (1.0 - p);
  };
  for (Eigen::Index d = 0; d < n; ++d) refresh(d);
  // Each candidate's gradient and curvature over the sample; a step then moves them by the
  // changes of r and w at the points it moved, through the transpose.
  Eigen::VectorXd g(candidates), h(candidates);
#pragma omp parallel for schedule(static)
  for (Eigen::Index c = 0; c < candidates; ++c) {
    double gc = 0, hc = 0;
    for (std::size_t e = start[static_cast<size_t>(c)]; e < start[static_cast<size_t>(c) + 1]; ++e) {
      gc += r[point[e]] * kern[e];
      hc += w[point[e]] * kern[e] * kern[e];
    }
    g[c] = gc;
    h[c] = hc + NystromFeatures<D>::kSupervisedRidge;
  }
  std::vector<char> chosen(static_cast<size_t>(candidates), 0);
  std::vector<Eigen::Index> picked;
  picked.reserve(static_cast<size_t>(components));
  while (static_cast<int>(picked.size()) < components) {
    Eigen::Index p = -1;
    double best = -1;
    for (Eigen::Index c = 0; c < candidates; ++c) {
      if (chosen[static_cast<size_t>(c)]) continue;
      const double v = g[c] * g[c] / h[c];
      if (v > best) {
        best = v;
        p = c;
      }
    }
    if (p < 0) break;
    chosen[static_cast<size_t>(p)] = 1;
    picked.push_back(p);
    const std::size_t e0 = start[static_cast<size_t>(p)], e1 = start[static_cast<size_t>(p) + 1];
    const double beta = lineSearch(
        [&](double b) {
          LossAt at;
          for (std::size_t e = e0; e < e1; ++e)
            addLogistic(f[point[e]] + b * kern[e], labels[point[e]], kern[e], at);
          return at;
        },
        NystromFeatures<D>::kSupervisedRidge);
    for (std::size_t e = e0; e < e1; ++e) {
      const Eigen::Index d = point[e];
      const double r0 = r[d], w0 = w[d];
      f[d] += beta * kern[e];
      refresh(d);
      const double dr = r[d] - r0, dw = w[d] - w0;
      for (std::size_t t = tstart[static_cast<size_t>(d)]; t < tstart[static_cast<size_t>(d) + 1]; ++t) {
        g[tcand[t]] += dr * tkern[t];
        h[tcand[t]] += dw * tkern[t] * tkern[t];
      }
    }
  }
  return picked;
}

}  // namespace

template <int D>
NystromFeatures<D>::NystromFeatures(const PointSet<D>& centres, double gamma)
    : centres_(centres), gamma_(gamma) {
  if (centres.rows() == 0) throw InvalidArgument("nystrom features: no inducing points");
  if (!centres.allFinite()) throw InvalidArgument("nystrom features: non-finite inducing points");
  detail::requirePositive(gamma, "nystrom features: gamma");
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
                                              int maxSamples, double gamma) {
  return chooseCentres(points, Eigen::VectorXi(), components, method, seed, maxSamples, gamma);
}

template <int D>
PointSet<D> NystromFeatures<D>::chooseCentres(const PointSet<D>& points,
                                              const Eigen::VectorXi& labels, int components,
                                              NystromCentres method, std::uint64_t seed,
                                              int maxSamples, double gamma) {
  if (components <= 0)
    throw InvalidArgument("nystrom features: components must be > 0, got " +
                          std::to_string(components));
  if (points.rows() == 0) throw InvalidArgument("nystrom features: no data to pick centres from");
  if (maxSamples < 0)
    throw InvalidArgument("nystrom features: maxSamples must be >= 0 (0: the method's default), got " +
                          std::to_string(maxSamples));
  if (method == NystromCentres::Greedy) detail::requirePositive(gamma, "nystrom features: gamma (greedy centres)");
  if (method == NystromCentres::Supervised) {
    detail::requirePositive(gamma, "nystrom features: gamma (supervised centres)");
    if (labels.size() != points.rows())
      throw InvalidArgument("nystrom features: supervised centres need a label for every point, got " +
                            std::to_string(labels.size()) + " labels for " +
                            std::to_string(points.rows()) + " points");
    if ((labels.array() != 0 && labels.array() != 1).any())
      throw InvalidArgument("nystrom features: supervised centres need labels 0 (free) or 1 (occupied)");
  }
  if (maxSamples == 0)
    maxSamples = method == NystromCentres::Greedy       ? kGreedySamples
                 : method == NystromCentres::Supervised ? kSupervisedSamples
                                                        : kKMeansSamples;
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
  Rng rng(seed);
  const Eigen::Index n = points.rows();
  if (method == NystromCentres::Random && n < components)
    throw InvalidArgument("nystrom features: " + std::to_string(components) +
                          " random centres requested from only " + std::to_string(n) + " points");
  // Random centres are a seeded uniform sample of M points; k-means and greedy selection run on a
  // seeded subsample (k-means: k-means++ seeding, then Lloyd iterations).
  const Eigen::Index ns = method == NystromCentres::Random
                              ? static_cast<Eigen::Index>(components)
                              : std::min<Eigen::Index>(n, std::max(maxSamples, components));
  PointSet<D> sample(ns, D);
  Eigen::VectorXi sampleLabels;
  if (ns == n) {
    sample = points;
    sampleLabels = labels;
  } else {
    std::vector<Eigen::Index> idx(static_cast<size_t>(n));
    for (Eigen::Index i = 0; i < n; ++i) idx[static_cast<size_t>(i)] = i;
    for (Eigen::Index i = 0; i < ns; ++i) {  // partial Fisher-Yates
      const auto j = i + static_cast<Eigen::Index>(rng.below(static_cast<std::uint64_t>(n - i)));
      std::swap(idx[static_cast<size_t>(i)], idx[static_cast<size_t>(j)]);
      sample.row(i) = points.row(idx[static_cast<size_t>(i)]);
    }
    if (labels.size() == n) {
      sampleLabels.resize(ns);
      for (Eigen::Index i = 0; i < ns; ++i) sampleLabels[i] = labels[idx[static_cast<size_t>(i)]];
    }
  }
  if (method == NystromCentres::Random) return sample;
  if (ns < components)
    throw InvalidArgument("nystrom features: " + std::to_string(components) + " " +
                          enumName(method) + " centres requested from only " +
                          std::to_string(ns) + " points");
  if (method == NystromCentres::Supervised) {
    const std::vector<Eigen::Index> picked = supervisedCentres<D>(
        sample, sampleLabels, components, gamma, kSupervisedNeglect, kSupervisedMaxPairs);
    PointSet<D> c(static_cast<Eigen::Index>(picked.size()), D);
    for (Eigen::Index k = 0; k < c.rows(); ++k) c.row(k) = sample.row(picked[static_cast<size_t>(k)]);
    return c;
  }
  if (method == NystromCentres::Greedy) {
    checkMemory(static_cast<double>(ns) * static_cast<double>(ns), 8.0,
                "nystrom features: greedy centres from " + std::to_string(ns) +
                    " samples (an S x S residual; option maxSamples)");
    const std::vector<Eigen::Index> picked = greedyCentres<D>(sample, components, gamma, kGreedyNeglect);
    PointSet<D> c(components, D);
    for (int k = 0; k < components; ++k) c.row(k) = sample.row(picked[static_cast<size_t>(k)]);
    return c;
  }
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

template class NystromFeatures<2>;
template class NystromFeatures<3>;

}  // namespace sfgmp
