/// \file test_concurrency.cpp
/// \brief The C++ concurrency contract (as std containers): const calls on one map may run at
/// once from any number of threads (each batch query also fans out on all cores), and give
/// exactly the results of the same calls made one after another. Run under ThreadSanitizer by
/// scripts/test.sh's tsan stage, where any data race fails the run.

#include "fixtures/worlds.hpp"
#include "sfgmp/hilbert_map.hpp"
#include "sfgmp/rkhs_planner.hpp"
#include "sfgmp/sfgmp_planner.hpp"
#if SFGMP_TEST_WITH_OMPL
#include "sfgmp/ompl/baselines.hpp"
#endif

#include <gtest/gtest.h>

#include <thread>
#include <vector>

namespace sfgmp {
namespace {

constexpr int kThreads = 4;

// Runs f(k) on kThreads threads at once, k = 0 .. kThreads - 1.
template <class F>
void onThreads(F&& f) {
  std::vector<std::thread> threads;
  for (int k = 0; k < kThreads; ++k) threads.emplace_back([&f, k] { f(k); });
  for (auto& t : threads) t.join();
}

PointSet<2> queryGrid(const Box<2>& b, int n) {
  PointSet<2> x(n * n, 2);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      x.row(i * n + j) << b.lo.x() + (b.hi.x() - b.lo.x()) * i / (n - 1),
          b.lo.y() + (b.hi.y() - b.lo.y()) * j / (n - 1);
  return x;
}

TEST(Concurrency, BatchQueriesFromManyThreadsMatchSerialQueries) {
  const HilbertMap<2>& map = test::fixtureMap();
  const PointSet<2> x = queryGrid(map.bounds(), 60);
  Eigen::VectorXd reference(x.rows());
  PointSet<2> referenceGradient(x.rows(), 2);
  for (Eigen::Index i = 0; i < x.rows(); ++i) {
    Vec<2> g;
    reference[i] = map.occupancy(Vec<2>(x.row(i).transpose()), g);
    referenceGradient.row(i) = g.transpose();
  }
  std::vector<Eigen::VectorXd> p(kThreads, Eigen::VectorXd(x.rows()));
  std::vector<PointSet<2>> g(kThreads, PointSet<2>(x.rows(), 2));
  onThreads([&](int k) {
    for (int repeat = 0; repeat < 3; ++repeat) map.occupancyBatch(x, p[k], g[k]);
  });
  for (int k = 0; k < kThreads; ++k) {
    EXPECT_EQ(p[k], reference) << "thread " << k;
    EXPECT_EQ(g[k], referenceGradient) << "thread " << k;
  }
}

TEST(Concurrency, PlannersSharingOneMapMatchSerialRuns) {
  const HilbertMap<2>& map = test::fixtureMap();
  const World<2> world = test::fixtureWorld();
  SfgmpOptions<2> so;
  so.maxIterations = 60;
  RkhsOptions<2> ro;
  ro.maxIterations = 60;
  auto sfgmp = [&](int k) {
    SfgmpOptions<2> o = so;
    o.seed = static_cast<std::uint64_t>(k);
    return SfgmpPlanner<2>(map, o).solve(world.start, world.goal);
  };
  auto rkhs = [&] { return RkhsPlanner<2>(map, ro).solve(world.start, world.goal); };
  std::vector<SfgmpResult<2>> serialS, parallelS(kThreads);
  std::vector<RkhsResult<2>> parallelR(kThreads);
  for (int k = 0; k < kThreads; ++k) serialS.push_back(sfgmp(k));
  const RkhsResult<2> serialR = rkhs();
  onThreads([&](int k) {
    parallelS[static_cast<std::size_t>(k)] = sfgmp(k);
    parallelR[static_cast<std::size_t>(k)] = rkhs();
  });
  for (int k = 0; k < kThreads; ++k) {
    const auto u = static_cast<std::size_t>(k);
    EXPECT_EQ(parallelS[u].status, serialS[u].status);
    EXPECT_EQ(parallelS[u].path, serialS[u].path) << "SFGMP, seed " << k;
    EXPECT_EQ(parallelR[u].path, serialR.path) << "RKHS, thread " << k;
  }
}

#if SFGMP_TEST_WITH_OMPL
TEST(Concurrency, OmplBaselinesSharingOneMapMatchSerialRuns) {
  const HilbertMap<2>& map = test::fixtureMap();
  const World<2> world = test::fixtureWorld();
  auto solve = [&](int k) {
    ompl::OmplOptions<2> o;
    o.seed = static_cast<std::uint32_t>(k + 1);
    o.timeBudget = 60.0;
    o.maxIterations = 400;  // the iteration cap, not the clock, ends each run
    const auto kind = k % 2 ? ompl::PlannerKind::RrtConnect : ompl::PlannerKind::RrtStar;
    return ompl::OmplPlanner<2>(map, kind, o).solve(world.start, world.goal);
  };
  std::vector<PlannerResult<2>> serial, parallel(kThreads);
  for (int k = 0; k < kThreads; ++k) serial.push_back(solve(k));
  onThreads([&](int k) { parallel[static_cast<std::size_t>(k)] = solve(k); });
  for (std::size_t k = 0; k < serial.size(); ++k) {
    EXPECT_EQ(parallel[k].status, serial[k].status) << "thread " << k;
    EXPECT_EQ(parallel[k].path, serial[k].path) << "thread " << k;
  }
}
#endif

}  // namespace
}  // namespace sfgmp
