// Hilbert map: Eq. (13) against finite differences, training against a naive oracle, and a fit
// on a world with known geometry.
#include "sfgmp/classification_metrics.hpp"
#include "sfgmp/hilbert_map.hpp"
#include "sfgmp/memory_budget.hpp"
#include "sfgmp/random.hpp"

#include <numeric>

#include <gtest/gtest.h>

#include <cmath>

namespace sfgmp {
namespace {

// A 2D world: the square room [0, 8]^2 with a disc pillar of radius 1 at (5, 3).
constexpr double kRoom = 8.0;
const Vec<2> kPillar(5.0, 3.0);
constexpr double kPillarRadius = 1.0;

// Distance along the ray from p in direction u to the first wall or pillar.
double castRay(const Vec<2>& p, const Vec<2>& u) {
  double t = std::numeric_limits<double>::infinity();
  for (int d = 0; d < 2; ++d) {
    if (u[d] > 1e-12) t = std::min(t, (kRoom - p[d]) / u[d]);
    if (u[d] < -1e-12) t = std::min(t, -p[d] / u[d]);
  }
  const Vec<2> m = p - kPillar;
  const double b = m.dot(u), c = m.squaredNorm() - kPillarRadius * kPillarRadius;
  const double disc = b * b - c;
  if (disc >= 0) {
    const double t0 = -b - std::sqrt(disc);
    if (t0 > 0) t = std::min(t, t0);
  }
  return t;
}

std::vector<LaserScan> roomScans(int count, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<LaserScan> scans;
  while (static_cast<int>(scans.size()) < count) {
    LaserScan s;
    s.x = rng.uniform(0.5, kRoom - 0.5);
    s.y = rng.uniform(0.5, kRoom - 0.5);
    if ((Vec<2>(s.x, s.y) - kPillar).norm() < kPillarRadius + 0.3) continue;
    s.theta = rng.uniform(-M_PI, M_PI);
    for (int i = 0; i < 180; ++i) {
      const double a = (i - 90) * M_PI / 180.0;
      s.angles.push_back(a);
      s.ranges.push_back(castRay(Vec<2>(s.x, s.y), Vec<2>(std::cos(s.theta + a), std::sin(s.theta + a))));
    }
    scans.push_back(s);
  }
  return scans;
}

LabelledPoints<2> roomData(int scans, std::uint64_t seed) {
  ScanSamplingOptions o;
  o.seed = seed;
  o.freePerMetre = 2.0;
  return scansToPoints(roomScans(scans, seed), o);
}

HilbertMapOptions quick(FeatureKind kind) {
  HilbertMapOptions o;
  o.features = kind;
  o.epochs = 2;
  if (kind != FeatureKind::Sparse) {
    o.gamma = 2.0;
    o.components = 120;
    o.learningRate = 0.2;
  }
  return o;
}

TEST(HilbertMap, FitOnKnownGeometryClassifiesHeldOutPoints) {
  const auto all = roomData(120, 1);
  LabelledPoints<2> train, test;
  splitByScanBlocks(all, 10, 4, train, test);
  ASSERT_GT(test.size(), 1000);
  const auto map = HilbertMap<2>::fit(train, HilbertMapOptions{});
  Eigen::VectorXd p(test.size());
  map.occupancyBatch(test.points, p);
  const auto report = classificationReport(p, test.labels);
  EXPECT_GT(report.auc, 0.97);
  EXPECT_GT(report.accuracy, 0.92);
  // Known geometry: walls and the pillar's rim are occupied, open floor is free.
  EXPECT_GT(map.occupancy(Vec<2>(kPillar[0] - kPillarRadius, kPillar[1])), 0.5);
  EXPECT_GT(map.occupancy(Vec<2>(0.0, 4.0)), 0.5);
  EXPECT_GT(map.occupancy(Vec<2>(4.0, kRoom)), 0.5);
  EXPECT_LT(map.occupancy(Vec<2>(2.0, 6.0)), 0.2);
  EXPECT_LT(map.occupancy(Vec<2>(6.5, 6.5)), 0.2);
  // Never observed (outside the walls): unknown stays near 0.5 or above, never confidently free.
  EXPECT_GT(map.occupancy(Vec<2>(-0.8, 4.0)), 0.4);
}

template <int D>
void checkGradient(const HilbertMap<D>& map, Rng& rng, const Box<D>& box) {
  const double h = 1e-6;
  for (int t = 0; t < 40; ++t) {
    Vec<D> x;
    for (int d = 0; d < D; ++d) x[d] = rng.uniform(box.lo[d], box.hi[d]);
    Vec<D> g;
    const double p = map.occupancy(x, g);
    EXPECT_NEAR(p, map.occupancy(x), 1e-14);
    for (int d = 0; d < D; ++d) {
      Vec<D> xp = x, xm = x;
      xp[d] += h;
      xm[d] -= h;
      const double fd = (map.occupancy(xp) - map.occupancy(xm)) / (2 * h);
      EXPECT_NEAR(g[d], fd, 1e-5 * (1 + std::abs(fd))) << toString(map.features().kind());
    }
  }
}

TEST(HilbertMap, OccupancyGradientMatchesFiniteDifferences2D) {
  const auto data = roomData(12, 2);
  Rng rng(5);
  Box<2> box;
  box.lo << 0.2, 0.2;
  box.hi << 7.8, 7.8;
  for (auto k : {FeatureKind::Sparse, FeatureKind::Fourier, FeatureKind::Nystrom})
    checkGradient<2>(HilbertMap<2>::fit(data, quick(k)), rng, box);
}

LabelledPoints<3> sphereData(std::uint64_t seed) {
  // Occupied points on a sphere of radius 1, free points inside a shell around it.
  Rng rng(seed);
  LabelledPoints<3> d;
  d.resize(4000);
  for (int i = 0; i < d.size(); ++i) {
    Vec<3> u(rng.normal(), rng.normal(), rng.normal());
    u.normalize();
    const bool occ = i % 2 == 0;
    const double r = occ ? 1.0 : rng.uniform(1.3, 2.0);
    d.points.row(i) = (r * u).transpose();
    d.labels[i] = occ ? 1 : 0;
    d.scan[i] = -1;
  }
  return d;
}

TEST(HilbertMap, OccupancyGradientMatchesFiniteDifferences3D) {
  const auto data = sphereData(3);
  Rng rng(6);
  Box<3> box;
  box.lo.setConstant(-1.8);
  box.hi.setConstant(1.8);
  for (auto k : {FeatureKind::Sparse, FeatureKind::Fourier, FeatureKind::Nystrom}) {
    auto o = quick(k);
    if (k == FeatureKind::Sparse) o.spacing = 0.2, o.gamma = 20;
    const auto map = HilbertMap<3>::fit(data, o);
    checkGradient<3>(map, rng, box);
    EXPECT_GT(map.occupancy(Vec<3>(1, 0, 0)), map.occupancy(Vec<3>(1.7, 0, 0)));
  }
}

TEST(HilbertMap, LazyL2MatchesNaiveSgd) {
  // Oracle: plain SGD applying the L2 shrinkage to every weight at every step.
  const auto data = roomData(3, 4);
  HilbertMapOptions o;
  o.l2 = 1e-2;
  o.learningRate = 0.3;
  o.decaySteps = 50;
  auto features = HilbertMap<2>::makeFeatures(data.points, o);
  HilbertMap<2> map(features->clone(), o, data.bounds());
  Eigen::VectorXd w = Eigen::VectorXd::Zero(features->size());
  FeatureRow<2> row;
  const int steps = 400;
  for (int i = 0; i < steps; ++i) {
    LabelledPoints<2> one;
    one.resize(1);
    one.points.row(0) = data.points.row(i);
    one.labels[0] = data.labels[i];
    one.scan[0] = 0;
    map.partialFit(one);
    const double eta = o.learningRate / (1.0 + i / o.decaySteps);
    features->evaluate(Vec<2>(data.points.row(i).transpose()), row, false);
    double z = 0;
    for (int k = 0; k < row.size; ++k) z += w[row.index[k]] * row.value[k];
    const double g = 1.0 / (1.0 + std::exp(-z)) - data.labels[i];
    for (int k = 0; k < row.size; ++k) w[row.index[k]] -= eta * g * row.value[k];
    w *= 1.0 - eta * o.l2;
  }
  EXPECT_EQ(map.steps(), steps);
  EXPECT_LT((map.weights() - w).cwiseAbs().maxCoeff(), 1e-12);
}

// The serial SGD the documentation describes, written out plainly: each epoch shuffles with
// Rng(seed ^ mixSeed(steps + 0x5eed)), visits SgdSchedule's order with each step's step size
// from its permutation position, and at every step shrinks every weight by 1 - eta l2.
Eigen::VectorXd naiveSerialSgd(const LabelledPoints<2>& data, const SparseFeatures<2>& features,
                               const HilbertMapOptions& o) {
  Eigen::VectorXd w = Eigen::VectorXd::Zero(features.size());
  const auto n = static_cast<std::size_t>(data.size());
  SgdSchedule<2> schedule(features, data.points);
  FeatureRow<2> row;
  std::int64_t steps = 0;
  for (int e = 0; e < o.epochs; ++e) {
    std::vector<std::uint32_t> perm(n);
    std::iota(perm.begin(), perm.end(), 0u);
    Rng rng(o.seed ^ mixSeed(static_cast<std::uint64_t>(steps) + 0x5eedULL));
    shuffle(perm.begin(), perm.end(), rng);
    auto eta = [&](std::size_t t) {
      return o.learningRate / std::pow(1.0 + static_cast<double>(steps + static_cast<std::int64_t>(t)) / o.decaySteps, o.decayPower);
    };
    schedule.build(perm, SgdSchedule<2>::roundEnds(n, [&](std::size_t t) {
      return std::log1p(-eta(t) * o.l2);
    }));
    for (std::size_t t = 0; t < n; ++t) {
      const std::uint32_t p = schedule.order()[t];
      const double step = eta(schedule.permutationPosition()[t]);
      features.evaluate(Vec<2>(data.points.row(p).transpose()), row, false);
      double z = 0;
      for (int k = 0; k < row.size; ++k) z += w[row.index[k]] * row.value[k];
      const double g = 1.0 / (1.0 + std::exp(-z)) - data.labels[p];
      for (int k = 0; k < row.size; ++k) w[row.index[k]] -= step * g * row.value[k];
      w *= 1.0 - step * o.l2;
    }
    steps += static_cast<std::int64_t>(n);
  }
  return w;
}

TEST(HilbertMap, ParallelSgdIsTheSerialSgdOverItsScheduleOnAnyNumberOfThreads) {
  const auto data = roomData(60, 12);  // enough steps for phases to run on several threads
  HilbertMapOptions o;
  o.l2 = 1e-3;
  o.decaySteps = 5e3;
  o.seed = 3;
  const auto features = HilbertMap<2>::makeFeatures(data.points, o);
  const Eigen::VectorXd oracle =
      naiveSerialSgd(data, dynamic_cast<const SparseFeatures<2>&>(*features), o);
  const double scale = oracle.cwiseAbs().maxCoeff();
  ASSERT_GT(scale, 0.1);
  std::vector<Eigen::VectorXd> weights;
  for (int threads : {1, 2, 2, 3}) {
    o.threads = threads;
    const auto map = HilbertMap<2>::fit(data, o);
    ASSERT_EQ(map.weights().size(), oracle.size());
    EXPECT_LT((map.weights() - oracle).cwiseAbs().maxCoeff(), 1e-12 * scale) << threads;
    weights.push_back(map.weights());
  }
  for (std::size_t i = 1; i < weights.size(); ++i) EXPECT_EQ(weights[i], weights[0]) << i;
}

TEST(HilbertMap, ParallelSgdWithL1IsDeterministicAcrossThreadCounts) {
  const auto data = roomData(40, 13);
  HilbertMapOptions o;
  o.l1 = 1e-5;
  o.seed = 4;
  o.threads = 1;
  const auto one = HilbertMap<2>::fit(data, o);
  o.threads = 2;
  const auto two = HilbertMap<2>::fit(data, o);
  const auto again = HilbertMap<2>::fit(data, o);
  EXPECT_EQ(one.weights(), two.weights());
  EXPECT_EQ(two.weights(), again.weights());
}

TEST(SgdSchedule, PhasesAreDisjointInFeaturesAndTheOrderIsAPermutation) {
  const auto data = roomData(20, 14);
  HilbertMapOptions o;
  const auto features = HilbertMap<2>::makeFeatures(data.points, o);
  const auto& f = dynamic_cast<const SparseFeatures<2>&>(*features);
  SgdSchedule<2> schedule(f, data.points);
  const auto n = static_cast<std::size_t>(data.size());
  std::vector<std::uint32_t> perm(n);
  std::iota(perm.begin(), perm.end(), 0u);
  Rng rng(1);
  shuffle(perm.begin(), perm.end(), rng);
  const auto ends = SgdSchedule<2>::roundEnds(n, {});
  schedule.build(perm, ends);
  std::vector<std::uint32_t> sorted = schedule.order();
  std::sort(sorted.begin(), sorted.end());
  for (std::size_t i = 0; i < n; ++i) ASSERT_EQ(sorted[i], i);
  // Within a phase, the blocks each group touches are touched by no other group; within a
  // group the permutation order is kept; a round holds exactly its permutation segment.
  std::vector<std::uint32_t> position(n);
  for (std::size_t t = 0; t < n; ++t) position[perm[t]] = static_cast<std::uint32_t>(t);
  const auto& gs = schedule.groupStart();
  const auto& ps = schedule.phaseStart();
  ASSERT_EQ(ps.size(), ends.size() * SgdSchedule<2>::kColours + 1);
  FeatureRow<2> row;
  std::size_t multiGroupPhases = 0;
  for (std::size_t p = 0; p + 1 < ps.size(); ++p) {
    std::vector<int> owner(f.blocks().size(), -1);
    const std::size_t round = p / SgdSchedule<2>::kColours;
    const std::size_t lo = round == 0 ? 0 : ends[round - 1], hi = ends[round];
    multiGroupPhases += ps[p + 1] - ps[p] > 1;
    for (std::size_t g = ps[p]; g < ps[p + 1]; ++g)
      for (std::size_t t = gs[g]; t < gs[g + 1]; ++t) {
        const std::uint32_t i = schedule.order()[t];
        ASSERT_EQ(schedule.permutationPosition()[t], position[i]);
        ASSERT_GE(position[i], lo);
        ASSERT_LT(position[i], hi);
        if (t > gs[g]) {
          ASSERT_LT(position[schedule.order()[t - 1]], position[i]);
        }
        f.evaluate(Vec<2>(data.points.row(i).transpose()), row, false);
        for (int k = 0; k < row.size; ++k) {
          int& o2 = owner[static_cast<std::size_t>(row.index[k] / SparseFeatures<2>::kBlockSize)];
          ASSERT_TRUE(o2 == -1 || o2 == static_cast<int>(g)) << "phase " << p;
          o2 = static_cast<int>(g);
        }
      }
  }
  EXPECT_GT(multiGroupPhases, 4u);
}

TEST(HilbertMap, HashedStorageMatchesTheDenseGridAndLeavesUnobservedSpaceAtThePrior) {
  // The dense grid: every block over the data's bounding box plus the margin, on the same
  // lattice. The hashed map allocates only where the data reach.
  auto data = roomData(30, 15);
  std::vector<bool> keep(static_cast<std::size_t>(data.size()));
  for (Eigen::Index i = 0; i < data.size(); ++i)  // leave the room's north-east quarter unseen
    keep[static_cast<std::size_t>(i)] = !(data.points(i, 0) > 4.5 && data.points(i, 1) > 4.5);
  data = data.select(keep);
  HilbertMapOptions o;
  o.seed = 5;
  const auto hashed = HilbertMap<2>::fit(data, o);
  Box<2> box = data.bounds();
  box.lo.array() -= o.margin;
  box.hi.array() += o.margin;
  HilbertMap<2> dense(std::make_unique<SparseFeatures<2>>(box, o.spacing, o.gamma, o.cutoff), o,
                      box);
  const int denseSize = dense.features().size();
  dense.train(data, o.epochs);
  EXPECT_EQ(dense.features().size(), denseSize);  // the box already held every block
  EXPECT_LT(hashed.features().size(), denseSize);
  EXPECT_LT(hashed.memoryBytes(), dense.memoryBytes());
  Rng rng(16);
  int unobserved = 0;
  for (int t = 0; t < 2000; ++t) {
    const Vec<2> x(rng.uniform(box.lo[0], box.hi[0]), rng.uniform(box.lo[1], box.hi[1]));
    Vec<2> gh, gd;
    const double ph = hashed.occupancy(x, gh), pd = dense.occupancy(x, gd);
    EXPECT_NEAR(ph, pd, 1e-14);
    EXPECT_LT((gh - gd).norm(), 1e-12 * (1 + gd.norm()));
    // Farther than the support radius plus a block from every observation: exactly the prior.
    const double nearest = (data.points.rowwise() - x.transpose()).rowwise().norm().minCoeff();
    const auto& sf = dynamic_cast<const SparseFeatures<2>&>(hashed.features());
    if (nearest > sf.radius() + SparseFeatures<2>::kBlockEdge * o.spacing * std::sqrt(2.0)) {
      ++unobserved;
      EXPECT_EQ(ph, 0.5);
      EXPECT_EQ(gh, Vec<2>::Zero());
      EXPECT_EQ(pd, 0.5);
    }
  }
  EXPECT_GT(unobserved, 50);
}

TEST(HilbertMap, StreamingAllocatesBlocksAndKeepsTrainedWeights) {
  const auto data = roomData(6, 17);
  LabelledPoints<2> west, east;
  std::vector<bool> inWest(static_cast<std::size_t>(data.size()));
  for (Eigen::Index i = 0; i < data.size(); ++i) inWest[static_cast<std::size_t>(i)] = data.points(i, 0) < 3.0;
  west = data.select(inWest);
  for (auto&& b : inWest) b = !b;
  east = data.select(inWest);
  HilbertMapOptions o;
  HilbertMap<2> map(HilbertMap<2>::makeFeatures(west.points, o), o, data.bounds());
  map.partialFit(west);
  const int before = map.features().size();
  const Eigen::VectorXd trained = map.weights();
  Eigen::Index farthest;
  east.points.col(0).maxCoeff(&farthest);
  const Vec<2> probe = east.points.row(farthest).transpose();
  EXPECT_EQ(map.occupancy(probe), 0.5);
  map.partialFit(east);
  EXPECT_GT(map.features().size(), before);
  EXPECT_NE(map.occupancy(probe), 0.5);
  // The west's weights kept their indices: far from the east's data they only shrank by the
  // common L2 factor of the east's steps.
  const auto& f = dynamic_cast<const SparseFeatures<2>&>(map.features());
  int far = 0;
  double factor = 0;
  for (int j = 0; j < before; ++j) {
    if (f.centre(j)[0] < 2.0 && trained[j] != 0) {
      const double r = map.weights()[j] / trained[j];
      if (far++ == 0) factor = r;
      EXPECT_NEAR(r, factor, 1e-12);
    }
  }
  EXPECT_GT(far, 100);
  EXPECT_LT(factor, 1.0);
  EXPECT_GT(factor, 0.99);
}

TEST(HilbertMap, MemoryBudgetStopsAFitBeforeItAllocates) {
  const auto data = roomData(10, 18);
  HilbertMapOptions o;
  o.spacing = 0.02;  // 25x the nodes of the default
  o.gamma = 1500;
  ScopedMemoryBudget budget(256 << 10);
  try {
    HilbertMap<2>::fit(data, o);
    FAIL() << "expected ResourceLimit";
  } catch (const ResourceLimit& e) {
    EXPECT_NE(std::string(e.what()).find("sparse features"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("memory budget"), std::string::npos) << e.what();
  }
}

TEST(HilbertMap, L1MakesWeightsSparserAndTrainingLowersTheObjective) {
  const auto data = roomData(20, 7);
  HilbertMapOptions o;
  o.epochs = 1;
  HilbertMap<2> untrained(HilbertMap<2>::makeFeatures(data.points, o), o, data.bounds());
  const double before = untrained.objective(data);
  const auto plain = HilbertMap<2>::fit(data, o);
  EXPECT_LT(plain.objective(data), before - 0.2);
  o.l1 = 1e-4;
  const auto lasso = HilbertMap<2>::fit(data, o);
  const auto zeros = [](const Eigen::VectorXd& w) { return (w.array() == 0.0).count(); };
  EXPECT_GT(zeros(lasso.weights()), zeros(plain.weights()));
  EXPECT_LT(lasso.objective(data), before);
}

TEST(HilbertMap, SameSeedSameMapDifferentSeedDifferentMap) {
  const auto data = roomData(10, 8);
  for (auto k : {FeatureKind::Sparse, FeatureKind::Fourier}) {
    auto o = quick(k);
    o.seed = 17;
    const auto a = HilbertMap<2>::fit(data, o);
    const auto b = HilbertMap<2>::fit(data, o);
    EXPECT_EQ(a.weights(), b.weights());
    o.seed = 18;
    const auto c = HilbertMap<2>::fit(data, o);
    EXPECT_NE(a.weights(), c.weights());
  }
}

TEST(HilbertMap, BatchQueriesEqualSingleQueries) {
  const auto data = roomData(10, 9);
  const auto map = HilbertMap<2>::fit(data, HilbertMapOptions{});
  PointSet<2> x = data.points.topRows(500);
  Eigen::VectorXd p(500), q(500);
  PointSet<2> g(500, 2);
  map.occupancyBatch(x, p);
  map.occupancyBatch(x, q, g);
  for (int i = 0; i < 500; ++i) {
    Vec<2> gi;
    const double pi = map.occupancy(Vec<2>(x.row(i).transpose()), gi);
    EXPECT_EQ(p[i], pi);
    EXPECT_EQ(q[i], pi);
    EXPECT_EQ(Vec<2>(g.row(i).transpose()), gi);
  }
  Eigen::VectorXd wrong(3);
  EXPECT_THROW(map.occupancyBatch(x, wrong), InvalidArgument);
}

TEST(HilbertMap, RejectsBadOptionsAndData) {
  HilbertMapOptions o;
  o.gamma = -1;
  EXPECT_THROW(o.validate(), InvalidArgument);
  o = {};
  o.learningRate = 2;
  o.l2 = 0.6;
  EXPECT_THROW(o.validate(), InvalidArgument);
  auto data = roomData(2, 10);
  data.points(3, 1) = std::nan("");
  EXPECT_THROW(HilbertMap<2>::fit(data, HilbertMapOptions{}), InvalidArgument);
  data = roomData(2, 10);
  data.labels[0] = 5;
  EXPECT_THROW(HilbertMap<2>::fit(data, HilbertMapOptions{}), InvalidArgument);
  LabelledPoints<2> empty;
  EXPECT_THROW(HilbertMap<2>::fit(empty, HilbertMapOptions{}), InvalidArgument);
}

TEST(HilbertMap, DenseTrainingIsTheSameWithAndWithoutTheRowCache) {
  // Fourier and Nystrom rows are computed once for all epochs when they fit a quarter of the
  // memory budget, else per chunk in every epoch: the same SGD either way.
  const auto data = roomData(20, 3);
  for (FeatureKind kind : {FeatureKind::Fourier, FeatureKind::Nystrom}) {
    HilbertMapOptions o = HilbertMapOptions::defaultsFor(kind);
    o.components = 64;
    o.gamma = 5.0;
    o.epochs = 2;
    // fit() in two parts: the features under the default budget (choosing supervised Nystrom
    // centres takes more than the tight one), then the training under either budget.
    auto untrained = [&] {
      return HilbertMap<2>(HilbertMap<2>::makeFeatures(data.points, o, data.labels), o,
                           HilbertMap<2>::boundsFor(data.points, o));
    };
    HilbertMap<2> cached = untrained(), chunks = untrained();
    cached.train(data, o.epochs);
    const double rowBytes = static_cast<double>(data.size()) * o.components * sizeof(float);
    {
      ScopedMemoryBudget tight(static_cast<std::uint64_t>(2 * rowBytes));  // the cache needs 4x
      chunks.train(data, o.epochs);
    }
    EXPECT_EQ(cached.steps(), chunks.steps());
    EXPECT_LT((cached.weights() - chunks.weights()).norm(), 1e-5 * cached.weights().norm())
        << toString(kind);
    for (Eigen::Index i = 0; i < data.size(); i += 97) {
      const Vec<2> x = data.points.row(i).transpose();
      EXPECT_NEAR(cached.occupancy(x), chunks.occupancy(x), 1e-6) << toString(kind);
    }
  }
}

// Options from the fields a caller gave: the given ones over the defaults of their feature kind
// and of the data's resolution (what `sfgmp fit` and sfgmp.fit_map use).
TEST(HilbertMap, OptionsWithGivenFieldsTakeTheirKindsDefaults) {
  HilbertMapOptions v;
  v.features = FeatureKind::Nystrom;
  v.components = 50;
  HilbertMapOptions expected = HilbertMapOptions::defaultsFor(FeatureKind::Nystrom);
  expected.components = 50;
  EXPECT_EQ(fieldsToText(HilbertMapOptions::withGiven(v, {"features", "components"})),
            fieldsToText(expected));
  // A sparse spacing without gamma keeps the kernel's width in lattice units; with gamma, both
  // are kept.
  v = HilbertMapOptions();
  v.spacing = 0.2;
  EXPECT_DOUBLE_EQ(HilbertMapOptions::withGiven(v, {"spacing"}).gamma, 15.0);
  v.gamma = 30;
  EXPECT_EQ(HilbertMapOptions::withGiven(v, {"spacing", "gamma"}).gamma, 30.0);
  // Data on a 0.2 m grid: the sparse lattice follows it unless spacing is given.
  v = HilbertMapOptions();
  v.seed = 3;
  const HilbertMapOptions coarse = HilbertMapOptions::withGiven(v, {"seed"}, 0.2);
  EXPECT_EQ(coarse.spacing, 0.2);
  EXPECT_EQ(coarse.seed, 3u);
  EXPECT_EQ(fieldsToText(HilbertMapOptions::withGiven(v, {}, 0.2)),
            fieldsToText(HilbertMapOptions::defaultsFor(FeatureKind::Sparse, 0.2)));
  EXPECT_THROW(HilbertMapOptions::withGiven(v, {"spacng"}), InvalidArgument);
}

TEST(HilbertMap, DenseDefaultsSeparateHeldOutScans) {
  // The dense kinds' defaults (defaultsFor: gamma 2, learning rate 5 over 3e4 steps, 5 epochs,
  // supervised Nystrom centres) separate held-out scans of the room.
  const auto all = roomData(60, 4);
  LabelledPoints<2> train, test;
  splitByScanBlocks(all, 10, 4, train, test);
  for (FeatureKind kind : {FeatureKind::Fourier, FeatureKind::Nystrom}) {
    HilbertMapOptions o = HilbertMapOptions::defaultsFor(kind);
    o.components = std::min(o.components, 150);  // the schedule is what is tested; fewer rows
    const HilbertMap<2> map = HilbertMap<2>::fit(train, o);
    Eigen::VectorXd p(test.size());
    map.occupancyBatch(test.points, p);
    EXPECT_GT(classificationReport(p, test.labels).auc, 0.9) << toString(kind);
  }
}

}  // namespace
}  // namespace sfgmp

