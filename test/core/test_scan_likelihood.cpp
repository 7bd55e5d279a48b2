/// \file test_scan_likelihood.cpp
/// \brief ScanLikelihoodModel against an analytic field whose occupied region and distances are
/// known in closed form (LogisticRoom: its logit is affine in the distance s to the nearest
/// surface, so the model's first-order distance is exact there: d(x) = s(x) - s_occ).

#include "logistic_room.hpp"
#include "sfgmp/memory_budget.hpp"
#include "sfgmp/scan_likelihood.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <thread>
#include <type_traits>
#include <vector>

namespace {

using sfgmp::Vec;
using sfgmp::test::LogisticRoom;
constexpr double kPi = 3.14159265358979323846;

sfgmp::ScanLikelihoodOptions exact(sfgmp::ScanLikelihoodOptions o = {}) {
  o.cache = false;
  return o;
}

sfgmp::LaserScan scanOf(const LogisticRoom& room, double x, double y, double theta, int beams) {
  sfgmp::LaserScan s;
  s.x = x;
  s.y = y;
  s.theta = theta;
  s.maxRange = 20;
  for (int i = 0; i < beams; ++i) {
    const double a = -kPi / 2 + kPi * i / (beams - 1);
    s.angles.push_back(a);
    s.ranges.push_back(room.cast(Vec<2>(x, y), theta + a));
  }
  return s;
}

}  // namespace

TEST(ScanLikelihood, FirstOrderDistanceIsExactForALogisticWallProfile) {
  LogisticRoom room;
  room.w = 0.15;  // an occupied core 8 cm deep
  const sfgmp::ScanLikelihoodModel model(room, exact());
  const auto& o = model.options();
  // p = occupiedThreshold at s_occ = w - logit(threshold) / k.
  const double sOcc = room.w - std::log(o.occupiedThreshold / (1 - o.occupiedThreshold)) / room.k;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-3.9, 3.9);
  int inside = 0, between = 0, clipped = 0;
  for (int i = 0; i < 2000; ++i) {
    const Vec<2> x(u(rng), u(rng));
    Vec<2> g;
    const double s = room.distance(x, g);
    const double expected = std::clamp(s - sOcc, 0.0, o.maxDistance);
    EXPECT_NEAR(model.distanceToOccupied(x), expected, 1e-6) << x.transpose();
    // The hit term is the closed form of that distance.
    const double hit = std::log(o.zHit * std::exp(-0.5 * expected * expected / (o.sigmaHit * o.sigmaHit)) +
                                o.zRandom / o.randomRange);
    EXPECT_NEAR(model.hitTerm(x), hit, 1e-9);
    const double p = room.occupancy(x);
    EXPECT_NEAR(model.freeTerm(x), std::log(o.freeOutlier + (1 - o.freeOutlier) * (1 - p)), 1e-12);
    inside += expected == 0;
    between += expected > 0 && expected < o.maxDistance;
    clipped += expected == o.maxDistance;
  }
  // The sample covered the three regimes.
  EXPECT_GT(inside, 5);
  EXPECT_GT(between, 100);
  EXPECT_GT(clipped, 100);
}

TEST(ScanLikelihood, ScanLikelihoodIsTheSumOfItsTerms) {
  const LogisticRoom room;
  sfgmp::ScanLikelihoodOptions o = exact();
  o.decimation = 3;
  o.freeSamples = 3;
  o.freeWeight = 0.4;
  o.rangeLimit = 4.0;
  const sfgmp::ScanLikelihoodModel model(room, o);
  sfgmp::LaserScan scan = scanOf(room, -1.0, 0.7, 0.3, 181);
  scan.ranges[6] = scan.maxRange;  // a no-return beam: no evidence
  // The scan's pose relative to a robot at (0.2, -0.1, 0.15): the same world beams.
  const Vec<3> robot(0.2, -0.1, 0.15);
  sfgmp::LaserScan local = scan;
  const double c = std::cos(robot.z()), s = std::sin(robot.z());
  local.x = c * (scan.x - robot.x()) + s * (scan.y - robot.y());
  local.y = -s * (scan.x - robot.x()) + c * (scan.y - robot.y());
  local.theta = scan.theta - robot.z();
  double brute = 0;
  int used = 0;
  for (size_t i = 0; i < scan.ranges.size(); i += 3) {
    const double r = scan.ranges[i];
    if (r >= scan.maxRange || r > o.rangeLimit) continue;
    ++used;
    const double a = scan.theta + scan.angles[i];
    const Vec<2> u(std::cos(a), std::sin(a)), at(scan.x, scan.y);
    brute += model.hitTerm(at + r * u);
    for (int k = 0; k < o.freeSamples; ++k) {
      const double t = r - o.freeMargin - k * o.freeStep;
      if (t > 0) brute += o.freeWeight * model.freeTerm(at + t * u);
    }
  }
  const sfgmp::PreparedScan prepared = model.prepare(local);
  EXPECT_EQ(static_cast<int>(prepared.size()), used);
  EXPECT_LT(used, 61);  // the no-return beam and the long ones were dropped
  EXPECT_NEAR(model.logLikelihood(prepared, robot), brute, 1e-9 * std::abs(brute));
  EXPECT_NEAR(model.logLikelihood(scan), brute, 1e-9 * std::abs(brute));

  sfgmp::LaserScan bad = scan;
  bad.ranges.pop_back();
  EXPECT_THROW(model.prepare(bad), sfgmp::InvalidArgument);
}

TEST(ScanLikelihood, TheTruePoseBeatsShiftedAndTurnedOnes) {
  const LogisticRoom room;
  for (const bool cached : {false, true}) {
    sfgmp::ScanLikelihoodOptions o;
    if (!cached) o = exact(o);
    const sfgmp::ScanLikelihoodModel model(room, o);
    int wins = 0, cases = 0;
    for (const auto& truth : {Vec<3>(-2, 1, 0.2), Vec<3>(1.0, 2.0, -1.9), Vec<3>(-1.5, -2.5, 2.6),
                               Vec<3>(2.5, -2.2, 1.0), Vec<3>(0, 0.8, -0.7)}) {
      const sfgmp::LaserScan scan = scanOf(room, truth.x(), truth.y(), truth.z(), 181);
      sfgmp::LaserScan local = scan;
      local.x = local.y = local.theta = 0;
      const sfgmp::PreparedScan beams = model.prepare(local);
      const double best = model.logLikelihood(beams, truth);
      for (const auto& off : {Vec<3>(0.25, 0, 0), Vec<3>(-0.25, 0, 0), Vec<3>(0, 0.25, 0),
                               Vec<3>(0, -0.25, 0), Vec<3>(0, 0, 5 * kPi / 180),
                               Vec<3>(0, 0, -5 * kPi / 180)}) {
        ++cases;
        wins += best > model.logLikelihood(beams, truth + off);
      }
    }
    EXPECT_EQ(wins, cases) << (cached ? "cached" : "exact");
  }
}

TEST(ScanLikelihood, CachedTermsInterpolateTheExactOnesAtTheLatticeNodes) {
  const LogisticRoom room;
  sfgmp::ScanLikelihoodOptions o;
  o.cacheResolution = 0.1;  // twice the field's resolution()
  const sfgmp::ScanLikelihoodModel cached(room, o);
  const sfgmp::ScanLikelihoodModel direct(room, exact(o));
  const Vec<2> lo = room.bounds().lo;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-4.4, 4.4);
  for (int i = 0; i < 3000; ++i) {
    const Vec<2> x(u(rng), u(rng));
    const int a = static_cast<int>(std::floor((x.x() - lo.x()) / 0.1));
    const int b = static_cast<int>(std::floor((x.y() - lo.y()) / 0.1));
    // Bilinear interpolation is a convex combination of the four surrounding nodes' values.
    for (const bool hit : {true, false}) {
      double mn = 1e300, mx = -1e300;
      for (int da : {0, 1})
        for (int db : {0, 1}) {
          const Vec<2> node(lo.x() + (a + da) * 0.1, lo.y() + (b + db) * 0.1);
          const double v = hit ? direct.hitTerm(node) : direct.freeTerm(node);
          mn = std::min(mn, v);
          mx = std::max(mx, v);
        }
      const double v = hit ? cached.hitTerm(x) : cached.freeTerm(x);
      const double tol = 1e-5 * (1 + std::abs(mn) + std::abs(mx));  // nodes are stored as float
      EXPECT_GE(v, mn - tol) << x.transpose();
      EXPECT_LE(v, mx + tol) << x.transpose();
    }
  }
  // At a node the cache holds the exact value.
  const Vec<2> node(lo.x() + 23 * 0.1, lo.y() + 41 * 0.1);
  EXPECT_NEAR(cached.hitTerm(node), direct.hitTerm(node), 1e-5);
  // Beyond the lattice the terms come straight from the field.
  const Vec<2> far(100, -100);
  EXPECT_EQ(cached.hitTerm(far), direct.hitTerm(far));
}

TEST(ScanLikelihood, ClearCacheForgetsAChangedField) {
  LogisticRoom room;
  sfgmp::ScanLikelihoodModel model(room);
  const Vec<2> x(3.7, 0.3);  // near the east wall
  const double before = model.hitTerm(x);
  room.w = 0.3;  // thicker walls: x is now near the occupied core
  EXPECT_EQ(model.hitTerm(x), before);  // stale until told
  model.clearCache();
  const sfgmp::ScanLikelihoodModel fresh(room, exact());
  EXPECT_NEAR(model.hitTerm(x), fresh.hitTerm(x), 0.1);
  EXPECT_GT(model.hitTerm(x), before);
}

TEST(ScanLikelihood, ConcurrentQueriesAgreeWithSerialOnes) {
  const LogisticRoom room;
  const sfgmp::ScanLikelihoodModel serial(room), shared(room);
  const sfgmp::LaserScan scan = scanOf(room, -1.0, 1.0, 0.4, 361);
  sfgmp::LaserScan local = scan;
  local.x = local.y = local.theta = 0;
  const sfgmp::PreparedScan beams = serial.prepare(local);
  std::vector<Vec<3>> poses;
  std::mt19937 rng(11);
  std::normal_distribution<double> n(0, 0.3);
  for (int i = 0; i < 400; ++i) poses.emplace_back(-1 + n(rng), 1 + n(rng), 0.4 + n(rng));
  std::vector<double> expected(poses.size()), got(poses.size());
  for (size_t i = 0; i < poses.size(); ++i) expected[i] = serial.logLikelihood(beams, poses[i]);
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&, t] {
      for (size_t i = static_cast<size_t>(t); i < poses.size(); i += 4)
        got[i] = shared.logLikelihood(beams, poses[i]);
    });
  for (auto& th : threads) th.join();
  for (size_t i = 0; i < poses.size(); ++i) EXPECT_EQ(got[i], expected[i]) << i;
}

TEST(ScanLikelihood, BadOptionsAndOversizedCachesAreRefused) {
  const LogisticRoom room;
  const auto refused = [&](auto set, const char* name) {
    sfgmp::ScanLikelihoodOptions o;
    set(o);
    try {
      sfgmp::ScanLikelihoodModel model(room, o);
      ADD_FAILURE() << name << " accepted";
    } catch (const sfgmp::InvalidArgument& e) {
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    }
  };
  refused([](auto& o) { o.decimation = 0; }, "decimation");
  refused([](auto& o) { o.sigmaHit = 0; }, "sigmaHit");
  refused([](auto& o) { o.zRandom = 0; }, "zRandom");
  refused([](auto& o) { o.occupiedThreshold = 1; }, "occupiedThreshold");
  refused([](auto& o) { o.freeSamples = -1; }, "freeSamples");
  refused([](auto& o) { o.cacheResolution = std::nan(""); }, "cacheResolution");
  sfgmp::ScopedMemoryBudget budget(1 << 20);
  sfgmp::ScanLikelihoodOptions fine;
  fine.cacheResolution = 1e-3;  // 9000^2 nodes
  EXPECT_THROW(sfgmp::ScanLikelihoodModel(room, fine), sfgmp::ResourceLimit);
}

// Every option is in the table (so in the .ini, and compared when the MRPT map decides whether
// to rebuild its model), with a valid default and a documented meaning.
TEST(ScanLikelihood, EveryOptionFieldIsInTheTableAndCompared) {
  const sfgmp::ScanLikelihoodOptions defaults;
  EXPECT_NO_THROW(sfgmp::validateFields(defaults));
  int fields = 0;
  sfgmp::forEachLeaf(defaults, [&](const std::string& path, const sfgmp::FieldInfo& info,
                                   const auto&) {
    ++fields;
    EXPECT_GT(std::string(info.doc).size(), 5u) << path;
    sfgmp::ScanLikelihoodOptions changed = defaults;
    // A valid different value: halve numbers (cacheResolution 0 -> 0.1), flip booleans.
    sfgmp::forEachLeaf(changed, [&](const std::string& p, const sfgmp::FieldInfo&, auto& v) {
      if (p != path) return;
      using M = std::remove_reference_t<decltype(v)>;
      if constexpr (std::is_same_v<M, bool>)
        v = !v;
      else if constexpr (std::is_integral_v<M>)
        v = v == 1 ? 2 : v / 2 + 1;
      else
        v = v == 0 ? 0.1 : v / 2;
    });
    EXPECT_NO_THROW(sfgmp::validateFields(changed)) << path;
    EXPECT_NE(sfgmp::fieldsToText(defaults), sfgmp::fieldsToText(changed)) << path;
  });
  EXPECT_EQ(fields, 15);
}
