// Every feature map's values against the kernel it approximates, and every Jacobian against
// central finite differences, in 2D and 3D.
#include "sfgmp/features.hpp"
#include "sfgmp/random.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>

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
  EXPECT_EQ(f.counts()[0], 11);
  EXPECT_EQ(f.counts()[1], 6);
  EXPECT_EQ(f.counts()[2], 4);
  // The feature with the largest value at a node is that node.
  const Vec<3> node = f.centre(123);
  FeatureRow<3> row;
  f.evaluate(node, row, false);
  int best = 0;
  for (int k = 1; k < row.size; ++k)
    if (row.value[k] > row.value[best]) best = k;
  EXPECT_EQ(row.index[best], 123);
  EXPECT_NEAR(row.value[best], 1.0, 1e-12);
}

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
  EXPECT_EQ(featureKindFromString("nystrom"), FeatureKind::Nystrom);
}

}  // namespace
}  // namespace sfgmp
