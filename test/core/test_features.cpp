// Every feature map's values against the kernel it approximates, and every Jacobian against
// central finite differences, in 2D and 3D.
#include "sfgmp/classification_metrics.hpp"
#include "sfgmp/dataset.hpp"
#include "sfgmp/features.hpp"
#include "sfgmp/hilbert_map.hpp"
#include "sfgmp/memory_budget.hpp"
#include "sfgmp/random.hpp"

#include <Eigen/Cholesky>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

namespace sfgmp {
namespace {

template <int D>
std::unique_ptr<FeatureMap<D>> makeMap(FeatureKind kind) {
  Box<D> b;
  b.lo.setConstant(-1.0);
  b.hi.setConstant(1.0);
  switch (kind) {
    case FeatureKind::Sparse: return std::make_unique<SparseFeatures<D>>(b, 0.1, 60.0, 1e-3);
    case FeatureKind::Fourier: return std::make_unique<RandomFourierFeatures<D>>(200, 5.0, 7);
    case FeatureKind::Nystrom: {
      Rng rng(3);
      PointSet<D> pts(400, D);
      for (int i = 0; i < pts.rows(); ++i)
        for (int d = 0; d < D; ++d) pts(i, d) = rng.uniform(-1, 1);
      return std::make_unique<NystromFeatures<D>>(
          NystromFeatures<D>::chooseCentres(pts, 50, NystromCentres::KMeans, 11), 5.0);
    }
  }
  return nullptr;
}

template <int D>
Eigen::VectorXd dense(const FeatureMap<D>& f, const Vec<D>& x) {
  FeatureRow<D> row;
  f.evaluate(x, row, false);
  Eigen::VectorXd v = Eigen::VectorXd::Zero(f.size());
  for (int k = 0; k < row.size; ++k) v[row.index[k]] = row.value[k];
  return v;
}

template <int D>
void checkJacobianAndDot(FeatureKind kind) {
  auto f = makeMap<D>(kind);
  Rng rng(42);
  Eigen::VectorXd w(f->size());
  for (int j = 0; j < w.size(); ++j) w[j] = rng.normal();
  Eigen::VectorXd v;
  f->queryWeights(w, v);
  const double h = 1e-6;
  for (int trial = 0; trial < 25; ++trial) {
    Vec<D> x;
    for (int d = 0; d < D; ++d) x[d] = rng.uniform(-0.8, 0.8);
    FeatureRow<D> row;
    f->evaluate(x, row, true);
    ASSERT_LE(row.size, f->maxActive());
    Eigen::VectorXd phi = dense(*f, x);
    // dot() agrees with w^T phi(x) computed from the explicit features.
    Vec<D> grad;
    EXPECT_NEAR(f->dot(v, x, &grad), w.dot(phi), 1e-9 * (1 + std::abs(w.dot(phi))));
    Vec<D> gradFd;
    for (int d = 0; d < D; ++d) {
      Vec<D> xp = x, xm = x;
      xp[d] += h;
      xm[d] -= h;
      const Eigen::VectorXd dphi = (dense(*f, xp) - dense(*f, xm)) / (2 * h);
      gradFd[d] = w.dot(dphi);
      for (int k = 0; k < row.size; ++k)
        EXPECT_NEAR(row.jacobian[k][d], dphi[row.index[k]], 1e-5 * (1 + std::abs(dphi[row.index[k]])))
            << toString(kind) << " feature " << row.index[k] << " axis " << d;
    }
    EXPECT_NEAR((grad - gradFd).norm(), 0.0, 1e-5 * (1 + gradFd.norm())) << toString(kind);
  }
}

TEST(Features, JacobianMatchesFiniteDifferences2D) {
  for (auto k : {FeatureKind::Sparse, FeatureKind::Fourier, FeatureKind::Nystrom})
    checkJacobianAndDot<2>(k);
}

TEST(Features, JacobianMatchesFiniteDifferences3D) {
  for (auto k : {FeatureKind::Sparse, FeatureKind::Fourier, FeatureKind::Nystrom})
    checkJacobianAndDot<3>(k);
}

template <int D>
double kernel(const Vec<D>& a, const Vec<D>& b, double gamma) {
  return std::exp(-gamma * (a - b).squaredNorm());
}

TEST(Features, FourierApproximatesRbfKernel) {
  RandomFourierFeatures<2> f(20000, 2.0, 5);
  Rng rng(1);
  for (int t = 0; t < 20; ++t) {
    Vec<2> a(rng.uniform(-1, 1), rng.uniform(-1, 1)), b(rng.uniform(-1, 1), rng.uniform(-1, 1));
    EXPECT_NEAR(dense(f, a).dot(dense(f, b)), kernel<2>(a, b, 2.0), 0.03);
  }
}

TEST(Features, NystromIsExactOnItsCentres) {
  Rng rng(2);
  PointSet<3> c(40, 3);
  for (int i = 0; i < c.rows(); ++i)
    for (int d = 0; d < 3; ++d) c(i, d) = rng.uniform(-1, 1);
  NystromFeatures<3> f(c, 1.0);
  for (int i = 0; i < 40; i += 7)
    for (int j = 0; j < 40; j += 5) {
      const Vec<3> a = c.row(i).transpose(), b = c.row(j).transpose();
      EXPECT_NEAR(dense(f, a).dot(dense(f, b)), kernel<3>(a, b, 1.0), 1e-6);
    }
}

TEST(Features, NystromRandomCentresAreDistinctDataPointsDrawnWithTheSeed) {
  Rng rng(8);
  PointSet<2> pts(400, 2);
  for (Eigen::Index i = 0; i < pts.rows(); ++i) pts.row(i) << rng.uniform(-3, 3), rng.uniform(-3, 3);
  const PointSet<2> a = NystromFeatures<2>::chooseCentres(pts, 40, NystromCentres::Random, 5);
  const PointSet<2> b = NystromFeatures<2>::chooseCentres(pts, 40, NystromCentres::Random, 5);
  const PointSet<2> c = NystromFeatures<2>::chooseCentres(pts, 40, NystromCentres::Random, 6);
  ASSERT_EQ(a.rows(), 40);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  std::vector<Eigen::Index> rows;
  for (Eigen::Index k = 0; k < a.rows(); ++k) {
    Eigen::Index found = -1;
    for (Eigen::Index i = 0; i < pts.rows(); ++i)
      if (pts.row(i) == a.row(k)) found = i;
    ASSERT_GE(found, 0) << "centre " << k << " is not a data point";
    rows.push_back(found);
  }
  std::sort(rows.begin(), rows.end());
  EXPECT_EQ(std::adjacent_find(rows.begin(), rows.end()), rows.end()) << "a point drawn twice";
  EXPECT_THROW(NystromFeatures<2>::chooseCentres(pts, 401, NystromCentres::Random, 5),
               InvalidArgument);
}

// Nystrom error of centres `m` (indices into x) over x: trace(K - K_xm K_mm^{-1} K_mx), directly.
double nystromError(const PointSet<2>& x, const std::vector<Eigen::Index>& m, double gamma) {
  const Eigen::Index n = x.rows(), k = static_cast<Eigen::Index>(m.size());
  Eigen::MatrixXd kxm(n, k), kmm(k, k);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < k; ++j)
      kxm(i, j) = std::exp(-gamma * (x.row(i) - x.row(m[static_cast<size_t>(j)])).squaredNorm());
  for (Eigen::Index a = 0; a < k; ++a)
    for (Eigen::Index b = 0; b < k; ++b)
      kmm(a, b) = kxm(m[static_cast<size_t>(a)], b);
  const Eigen::MatrixXd proj = kxm * kmm.ldlt().solve(kxm.transpose());
  return static_cast<double>(n) - proj.trace();
}

// Greedy centres against a brute-force greedy search: at every step the point that minimises the
// Nystrom error of the centres so far plus it, each error computed from scratch.
TEST(Features, NystromGreedyCentresEqualABruteForceGreedySearch) {
  Rng rng(21);
  PointSet<2> pts(120, 2);
  for (Eigen::Index i = 0; i < pts.rows(); ++i) pts.row(i) << rng.uniform(-3, 3), rng.uniform(-2, 2);
  const double gamma = 2.0;
  const int m = 15;
  // max_samples >= N: the sample is the data itself.
  const PointSet<2> c = NystromFeatures<2>::chooseCentres(pts, m, NystromCentres::Greedy, 4, 500, gamma);
  ASSERT_EQ(c.rows(), m);
  std::vector<Eigen::Index> chosen;
  double previous = static_cast<double>(pts.rows());
  for (int k = 0; k < m; ++k) {
    Eigen::Index best = -1;
    double bestError = 0;
    for (Eigen::Index i = 0; i < pts.rows(); ++i) {
      if (std::find(chosen.begin(), chosen.end(), i) != chosen.end()) continue;
      std::vector<Eigen::Index> trial = chosen;
      trial.push_back(i);
      const double e = nystromError(pts, trial, gamma);
      if (best < 0 || e < bestError) {
        best = i;
        bestError = e;
      }
    }
    chosen.push_back(best);
    EXPECT_EQ(c.row(k), pts.row(best)) << "step " << k;
    EXPECT_LT(bestError, previous);
    previous = bestError;
  }
  // Seeded: the same seed gives the same centres, whichever sample size draws them.
  EXPECT_EQ(c, NystromFeatures<2>::chooseCentres(pts, m, NystromCentres::Greedy, 4, 500, gamma));
  const PointSet<2> s1 = NystromFeatures<2>::chooseCentres(pts, m, NystromCentres::Greedy, 4, 60, gamma);
  EXPECT_EQ(s1, NystromFeatures<2>::chooseCentres(pts, m, NystromCentres::Greedy, 4, 60, gamma));
  EXPECT_NE(s1, NystromFeatures<2>::chooseCentres(pts, m, NystromCentres::Greedy, 5, 60, gamma));
}

// On greedy centres the features reproduce the kernel between centres (phi(c_i).phi(c_j) =
// k(c_i, c_j), as K_mm^{-1/2} K_mm K_mm^{-1/2} = I), and greedy centres leave less Nystrom error
// over the data than uniformly drawn ones.
TEST(Features, NystromGreedyCentresReproduceTheKernelAndApproximateBetterThanUniform) {
  Rng rng(22);
  PointSet<2> pts(600, 2);
  for (Eigen::Index i = 0; i < pts.rows(); ++i) {
    // Clustered data: three blobs of different sizes.
    const int blob = i % 6 == 0 ? 0 : (i % 6 < 3 ? 1 : 2);
    const double cx[] = {-3, 0, 3}, sd[] = {1.0, 0.5, 0.25};
    pts.row(i) << cx[blob] + sd[blob] * rng.normal(), sd[blob] * rng.normal();
  }
  const double gamma = 2.0;
  const int m = 30;
  const PointSet<2> c = NystromFeatures<2>::chooseCentres(pts, m, NystromCentres::Greedy, 1, 0, gamma);
  NystromFeatures<2> f(c, gamma);
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < m; ++j) {
      const Vec<2> a = c.row(i).transpose(), b = c.row(j).transpose();
      EXPECT_NEAR(dense(f, a).dot(dense(f, b)), std::exp(-gamma * (a - b).squaredNorm()), 1e-8);
    }
  auto error = [&](const PointSet<2>& centres) {
    NystromFeatures<2> g(centres, gamma);
    double e = 0;
    for (Eigen::Index i = 0; i < pts.rows(); ++i) e += 1.0 - dense(g, Vec<2>(pts.row(i).transpose())).squaredNorm();
    return e;
  };
  const double greedy = error(c);
  for (std::uint64_t seed = 0; seed < 5; ++seed)
    EXPECT_LT(greedy, error(NystromFeatures<2>::chooseCentres(pts, m, NystromCentres::Random, seed)))
        << "seed " << seed;
}

TEST(Features, NystromGreedyCentresOnDuplicatesAndBadArguments) {
  // Five distinct locations, eight centres: the five, then the rest of the sample in order.
  PointSet<2> pts(20, 2);
  for (Eigen::Index i = 0; i < pts.rows(); ++i) pts.row(i) << static_cast<double>(i % 5), 0.0;
  const PointSet<2> c = NystromFeatures<2>::chooseCentres(pts, 8, NystromCentres::Greedy, 0, 0, 2.0);
  ASSERT_EQ(c.rows(), 8);
  std::vector<double> first;
  for (int k = 0; k < 5; ++k) first.push_back(c(k, 0));
  std::sort(first.begin(), first.end());
  EXPECT_EQ(first, (std::vector<double>{0, 1, 2, 3, 4}));
  NystromFeatures<2> f(c, 2.0);  // the pseudo-inverse ignores the repeats
  EXPECT_NEAR(dense(f, Vec<2>(1.0, 0.0)).squaredNorm(), 1.0, 1e-8);
  auto message = [&](int samples, double gamma) {
    try {
      NystromFeatures<2>::chooseCentres(pts, 8, NystromCentres::Greedy, 0, samples, gamma);
    } catch (const InvalidArgument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message(0, 0.0).find("gamma"), std::string::npos);
  EXPECT_NE(message(-1, 2.0).find("maxSamples"), std::string::npos);
  EXPECT_EQ(message(0, 2.0), "");
  EXPECT_THROW(NystromFeatures<2>::chooseCentres(pts, 21, NystromCentres::Greedy, 0, 0, 2.0),
               InvalidArgument);
}

// Supervised centres worked out from scratch: every step scores every candidate over the whole
// sample (g_c = sum_s (y_s - p_s) k_cs, h_c = sum_s p_s (1 - p_s) k_cs^2 + ridge, kernel values at
// or below the neglect threshold left out) and moves the fit by beta k(., c), beta the loss's
// minimiser along k(., c) by damped Newton steps. Returns the picked candidates and the logistic
// loss over the sample after each step.
template <int D>
std::vector<Eigen::Index> bruteForceSupervised(const PointSet<D>& x, const Eigen::VectorXi& y,
                                               Eigen::Index candidates, int m, double gamma,
                                               std::vector<double>& losses) {
  using N = NystromFeatures<D>;
  const Eigen::Index n = x.rows();
  auto k = [&](Eigen::Index a, Eigen::Index b) {
    const double v = std::exp(-gamma * (x.row(a) - x.row(b)).squaredNorm());
    return v > N::kSupervisedNeglect ? v : 0.0;
  };
  const double rate = std::clamp(y.cast<double>().mean(), 1e-3, 1.0 - 1e-3);
  Eigen::VectorXd f = Eigen::VectorXd::Constant(n, std::log(rate / (1 - rate)));
  auto loss = [&] {
    double l = 0;
    for (Eigen::Index s = 0; s < n; ++s) l += std::log1p(std::exp(f[s])) - y[s] * f[s];
    return l;
  };
  losses = {loss()};
  std::vector<Eigen::Index> picked;
  for (int step = 0; step < m; ++step) {
    Eigen::Index best = -1;
    double bestScore = -1;
    for (Eigen::Index c = 0; c < candidates; ++c) {
      if (std::find(picked.begin(), picked.end(), c) != picked.end()) continue;
      double g = 0, h = 0;
      for (Eigen::Index s = 0; s < n; ++s) {
        const double p = 1 / (1 + std::exp(-f[s])), kc = k(c, s);
        g += (y[s] - p) * kc;
        h += p * (1 - p) * kc * kc;
      }
      h += N::kSupervisedRidge;
      if (g * g / h > bestScore) {
        bestScore = g * g / h;
        best = c;
      }
    }
    picked.push_back(best);
    // The loss along k(., best) over the points it reaches, with its first two derivatives.
    auto along = [&](double b, double& g, double& h) {
      double l = 0;
      g = h = 0;
      for (Eigen::Index s = 0; s < n; ++s)
        if (k(best, s) > 0) {
          const double z = f[s] + b * k(best, s), q = 1 / (1 + std::exp(-z));
          l += std::log1p(std::exp(-std::abs(z))) + std::max(z, 0.0) - y[s] * z;
          g += (q - y[s]) * k(best, s);
          h += q * (1 - q) * k(best, s) * k(best, s);
        }
      return l;
    };
    double beta = 0, g = 0, h = 0, gn = 0, hn = 0;
    double at = along(0, g, h);
    for (int it = 0; it < 20; ++it) {
      double d = -g / (h + N::kSupervisedRidge), next = 0;
      while (std::abs(d) > 1e-12 && !((next = along(beta + d, gn, hn)) <= at)) d *= 0.5;
      if (!(std::abs(d) > 1e-12)) break;
      beta += d;
      at = next;
      g = gn;
      h = hn;
      if (std::abs(d) < 1e-6 * std::max(1.0, std::abs(beta))) break;
    }
    for (Eigen::Index s = 0; s < n; ++s) f[s] += beta * k(best, s);
    losses.push_back(loss());
  }
  return picked;
}

// A wall: occupied within 0.25 m of the line x = 1, free elsewhere, over [-3, 3] x [-2, 2].
template <int D>
LabelledPoints<D> wallScene(Eigen::Index n, std::uint64_t seed) {
  Rng rng(seed);
  LabelledPoints<D> data;
  data.resize(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (int a = 0; a < D; ++a) data.points(i, a) = a == 0 ? rng.uniform(-3, 3) : rng.uniform(-2, 2);
    data.labels[i] = std::abs(data.points(i, 0) - 1.0) < 0.25 ? 1 : 0;
    data.scan[i] = -1;
  }
  return data;
}

template <int D>
void expectSupervisedEqualsBruteForce(Eigen::Index n, int m) {
  const LabelledPoints<D> data = wallScene<D>(n, 31 + D);
  const double gamma = 2.0;
  // max_samples >= N: the sample is the data itself, the candidates its first max(4 M, N / 15).
  const PointSet<D> c = NystromFeatures<D>::chooseCentres(data.points, data.labels, m,
                                                          NystromCentres::Supervised, 4, 1000, gamma);
  ASSERT_EQ(c.rows(), m);
  std::vector<double> losses;
  const Eigen::Index candidates = std::min<Eigen::Index>(n, std::max<Eigen::Index>(4 * m, n / 15));
  const std::vector<Eigen::Index> expected =
      bruteForceSupervised<D>(data.points, data.labels, candidates, m, gamma, losses);
  for (int k = 0; k < m; ++k) EXPECT_EQ(c.row(k), data.points.row(expected[static_cast<size_t>(k)])) << "step " << k;
  // Each step lowers the loss over the sample.
  for (int k = 0; k < m; ++k) EXPECT_LT(losses[static_cast<size_t>(k) + 1], losses[static_cast<size_t>(k)]) << "step " << k;
}

TEST(Features, NystromSupervisedCentresEqualAForwardFitWorkedOutFromScratch) {
  expectSupervisedEqualsBruteForce<2>(240, 12);
  expectSupervisedEqualsBruteForce<3>(180, 8);
}

// Where the labels change is where the centres go, and a map on them scores better on held-out
// points than maps on uniformly drawn centres of the same number.
TEST(Features, NystromSupervisedCentresGoToTheWallAndScoreBetterThanUniform) {
  const LabelledPoints<2> train = wallScene<2>(4000, 1), test = wallScene<2>(2000, 2);
  const int m = 16;
  const PointSet<2> c = NystromFeatures<2>::chooseCentres(train.points, train.labels, m,
                                                          NystromCentres::Supervised, 0, 0, 2.0);
  // Centres on the wall and on the free space beside it (whose logit the wall's kernels raise):
  // uniform draws put a sixth of theirs within 0.5 m of the wall's axis and half within 1.5 m.
  ASSERT_EQ(c.rows(), m);
  int onWall = 0, beside = 0;
  for (Eigen::Index k = 0; k < m; ++k) {
    onWall += std::abs(c(k, 0) - 1.0) < 0.5;
    beside += std::abs(c(k, 0) - 1.0) < 1.5;
  }
  EXPECT_GE(onWall, m / 3);
  EXPECT_GE(beside, 3 * m / 4);
  EXPECT_LT(std::abs(c(0, 0) - 1.0), 0.25);  // the first centre is on the wall
  auto auc = [&](NystromCentres method, std::uint64_t seed) {
    HilbertMapOptions o = HilbertMapOptions::defaultsFor(FeatureKind::Nystrom);
    o.components = m;
    o.centres = method;
    o.seed = seed;
    const HilbertMap<2> map = HilbertMap<2>::fit(train, o);
    Eigen::VectorXd p(test.size());
    map.occupancyBatch(test.points, p);
    return classificationReport(p, test.labels).auc;
  };
  const double supervised = auc(NystromCentres::Supervised, 0);
  EXPECT_GT(supervised, 0.95);
  for (std::uint64_t seed = 0; seed < 5; ++seed)
    EXPECT_GT(supervised, auc(NystromCentres::Random, seed)) << "seed " << seed;
}

// 60,000 points in a 1 m square: every candidate reaches every point (2.4e8 pairs, 6.7 GB). The
// sample shrinks until the pairs are at most kSupervisedMaxPairs, so the selection fits 1 GiB.
TEST(Features, NystromSupervisedCentresOnDenseDataStayWithinTheirPairBound) {
  Rng rng(40);
  LabelledPoints<2> data;
  data.resize(60000);
  for (Eigen::Index i = 0; i < data.size(); ++i) {
    data.points.row(i) << rng.uniform(0, 1), rng.uniform(0, 1);
    data.labels[i] = data.points(i, 0) > 0.5;
    data.scan[i] = -1;
  }
  const ScopedMemoryBudget budget(std::uint64_t{1} << 30);
  const PointSet<2> c = NystromFeatures<2>::chooseCentres(data.points, data.labels, 8,
                                                          NystromCentres::Supervised, 0, 0, 2.0);
  ASSERT_EQ(c.rows(), 8);
  EXPECT_EQ(c, NystromFeatures<2>::chooseCentres(data.points, data.labels, 8,
                                                 NystromCentres::Supervised, 0, 0, 2.0));
}

TEST(Features, NystromSupervisedCentresNeedLabelsAndAreSeeded) {
  const LabelledPoints<2> data = wallScene<2>(300, 3);
  auto message = [&](const Eigen::VectorXi& labels, double gamma) {
    try {
      NystromFeatures<2>::chooseCentres(data.points, labels, 8, NystromCentres::Supervised, 0, 0, gamma);
    } catch (const InvalidArgument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message(Eigen::VectorXi(), 2.0).find("label"), std::string::npos);
  EXPECT_NE(message(data.labels.head(10), 2.0).find("10 labels for 300 points"), std::string::npos);
  EXPECT_NE(message(Eigen::VectorXi::Constant(300, 2), 2.0).find("labels 0"), std::string::npos);
  EXPECT_NE(message(data.labels, 0.0).find("gamma"), std::string::npos);
  EXPECT_EQ(message(data.labels, 2.0), "");
  // The points-only overload and makeFeatures without labels refuse supervised centres.
  EXPECT_THROW(NystromFeatures<2>::chooseCentres(data.points, 8, NystromCentres::Supervised, 0, 0, 2.0),
               InvalidArgument);
  HilbertMapOptions o = HilbertMapOptions::defaultsFor(FeatureKind::Nystrom);
  o.components = 8;
  EXPECT_EQ(o.centres, NystromCentres::Supervised);
  EXPECT_THROW(HilbertMap<2>::makeFeatures(data.points, o), InvalidArgument);
  EXPECT_EQ(HilbertMap<2>::makeFeatures(data.points, o, data.labels)->size(), 8);
  // Seeded: the same seed gives the same centres; on a sample smaller than the data another
  // seed gives others.
  auto pick = [&](std::uint64_t seed) {
    return NystromFeatures<2>::chooseCentres(data.points, data.labels, 8, NystromCentres::Supervised,
                                             seed, 100, 2.0);
  };
  EXPECT_EQ(pick(7), pick(7));
  EXPECT_NE(pick(7), pick(8));
  // One class only: nothing to explain, still M finite centres.
  const PointSet<2> flat = NystromFeatures<2>::chooseCentres(
      data.points, Eigen::VectorXi::Zero(300), 8, NystromCentres::Supervised, 0, 0, 2.0);
  ASSERT_EQ(flat.rows(), 8);
  EXPECT_TRUE(flat.allFinite());
}

TEST(Features, SparseMatchesTruncatedKernelAndTouchesFewFeatures) {
  Box<2> b;
  b.lo << -2, -2;
  b.hi << 2, 2;
  SparseFeatures<2> f(b, 0.1, 60.0, 1e-3);
  EXPECT_LT(f.maxActive(), 60);  // "a query touches only the few tens of features near it"
  Rng rng(9);
  for (int t = 0; t < 20; ++t) {
    Vec<2> x(rng.uniform(-1.5, 1.5), rng.uniform(-1.5, 1.5));
    const Eigen::VectorXd phi = dense(f, x);
    // Brute force over all centres.
    for (int j = 0; j < f.size(); ++j) {
      const double k = kernel<2>(x, f.centre(j), 60.0);
      const double expected = k > 1e-3 ? (k - 1e-3) / (1 - 1e-3) : 0.0;
      ASSERT_NEAR(phi[j], expected, 1e-12) << "feature " << j;
    }
  }
  // Far outside the grid nothing is active.
  FeatureRow<2> row;
  f.evaluate(Vec<2>(10, 10), row, true);
  EXPECT_EQ(row.size, 0);
}

TEST(Features, SparseCentreIndexing3D) {
  Box<3> b;
  b.lo << 0, 0, 0;
  b.hi << 1, 0.5, 0.3;
  SparseFeatures<3> f(b, 0.1, 100.0, 1e-2);
  // Nodes 0..10 x 0..5 x 0..3 cover the box: two blocks of 8 along x, one along y and z.
  ASSERT_EQ(f.blocks().size(), 2u);
  EXPECT_EQ(f.size(), 2 * SparseFeatures<3>::kBlockSize);
  EXPECT_GE(f.slot(SparseFeatures<3>::Block(1, 0, 0)), 0);
  EXPECT_EQ(f.slot(SparseFeatures<3>::Block(0, 1, 0)), -1);
  // Every feature index names its node, and the feature largest at a node is that node's.
  for (int j : {0, 123, 511, 512, 700, 1023}) {
    const Vec<3> node = f.centre(j);
    EXPECT_EQ(f.nearestNode(node), f.node(j));
    FeatureRow<3> row;
    f.evaluate(node, row, false);
    int best = 0;
    for (int k = 1; k < row.size; ++k)
      if (row.value[k] > row.value[best]) best = k;
    EXPECT_EQ(row.index[best], j);
    EXPECT_NEAR(row.value[best], 1.0, 1e-12);
  }
}

template <int D>
void checkUnallocatedSpaceHasNoFeatures() {
  // A lattice with blocks only around a few points: evaluate() and dot() agree with the explicit
  // truncated kernel over the allocated nodes, and far away nothing is active.
  Rng rng(D);
  PointSet<D> pts(5, D);
  for (int i = 0; i < pts.rows(); ++i)
    for (int d = 0; d < D; ++d) pts(i, d) = rng.uniform(-3, 3);
  SparseFeatures<D> f(Vec<D>::Constant(-0.05), 0.1, 60.0, 1e-3);
  EXPECT_EQ(f.size(), 0);
  FeatureRow<D> row;
  f.evaluate(Vec<D>(pts.row(0).transpose()), row, true);
  EXPECT_EQ(row.size, 0);
  const Eigen::Index added = f.allocate(pts);
  EXPECT_GT(added, 0);
  EXPECT_EQ(f.allocate(pts), 0);  // idempotent
  EXPECT_LE(static_cast<Eigen::Index>(f.blocks().size()), 5 * (1 << D));
  Eigen::VectorXd w(f.size());
  for (int j = 0; j < w.size(); ++j) w[j] = rng.normal();
  for (int t = 0; t < 40; ++t) {
    // Near the points (complete supports) and half-way out (partial or empty supports).
    Vec<D> x = pts.row(t % pts.rows()).transpose();
    for (int d = 0; d < D; ++d) x[d] += rng.uniform(-0.3, 0.3) * (t < 20 ? 1.0 : 3.0);
    double z = 0;
    Vec<D> g = Vec<D>::Zero();
    for (int j = 0; j < f.size(); ++j) {
      const Vec<D> c = f.centre(j);
      const double k = kernel<D>(x, c, 60.0);
      if (k <= 1e-3) continue;
      z += w[j] * (k - 1e-3) / (1 - 1e-3);
      g += w[j] * (-2.0 * 60.0 * (x - c) * k / (1 - 1e-3));
    }
    Vec<D> grad;
    EXPECT_NEAR(f.dot(w, x, &grad), z, 1e-12 * (1 + std::abs(z)));
    EXPECT_LT((grad - g).norm(), 1e-10 * (1 + g.norm()));
    f.evaluate(x, row, false);
    double zRow = 0;
    for (int k = 0; k < row.size; ++k) zRow += w[row.index[k]] * row.value[k];
    EXPECT_NEAR(zRow, z, 1e-12 * (1 + std::abs(z)));
  }
  Vec<D> far = Vec<D>::Constant(50.0), grad;
  EXPECT_EQ(f.dot(w, far, &grad), 0.0);
  EXPECT_EQ(grad, Vec<D>::Zero());
  EXPECT_EQ(f.dot(w, Vec<D>::Constant(1e300), &grad), 0.0);
  EXPECT_EQ(f.dot(w, Vec<D>::Constant(std::nan("")), &grad), 0.0);
  EXPECT_THROW(f.allocate(PointSet<D>::Constant(1, D, 1e12)), InvalidArgument);
}

TEST(Features, SparseBlocksExistOnlyWhereAllocated2D) { checkUnallocatedSpaceHasNoFeatures<2>(); }
TEST(Features, SparseBlocksExistOnlyWhereAllocated3D) { checkUnallocatedSpaceHasNoFeatures<3>(); }

TEST(Features, SparseQueriesFarOutsideTheGridHaveNoActiveFeature) {
  // Found by fuzz_map: window ends beyond any int were cast before being clipped to the grid.
  Box<2> b;
  b.hi << 1, 1;
  const SparseFeatures<2> f(b, 0.1, 60, 1e-3);
  for (const Vec<2>& x : {Vec<2>(1e300, 0.5), Vec<2>(0.5, -1e300), Vec<2>(-3e9, 4e9)}) {
    FeatureRow<2> row;
    f.evaluate(x, row, true);
    EXPECT_EQ(row.size, 0) << x.transpose();
  }
}

TEST(Features, InvalidParametersThrowNamingThem) {
  Box<2> b;
  b.hi << 1, 1;
  EXPECT_THROW(SparseFeatures<2>(b, 0.0, 60, 1e-3), InvalidArgument);
  EXPECT_THROW(SparseFeatures<2>(b, 0.1, -1, 1e-3), InvalidArgument);
  EXPECT_THROW(SparseFeatures<2>(b, 0.1, 60, 1.5), InvalidArgument);
  EXPECT_THROW(RandomFourierFeatures<2>(0, 1.0, 1), InvalidArgument);
  try {
    SparseFeatures<2>(b, 0.1, 0.01, 1e-3);  // support far too wide for the spacing
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("radius"), std::string::npos);
  }
  // A support so wide that its node span is infinite (found by fuzz_map): the same error, no
  // float-to-int overflow.
  EXPECT_THROW(SparseFeatures<2>(b, 0.1, 1e-320, 1e-3), InvalidArgument);
  EXPECT_THROW(SparseFeatures<2>(b, 1e-320, 60, 1e-3), InvalidArgument);
  EXPECT_THROW(featureKindFromString("wavelet"), InvalidArgument);
  {  // a dense grid over a box that does not fit the memory budget fails before allocating
    ScopedMemoryBudget budget(1 << 20);
    Box<3> big;
    big.hi << 100, 100, 10;
    EXPECT_THROW(SparseFeatures<3>(big, 0.1, 60, 1e-3), ResourceLimit);
  }
  EXPECT_EQ(featureKindFromString("nystrom"), FeatureKind::Nystrom);
}

}  // namespace
}  // namespace sfgmp
