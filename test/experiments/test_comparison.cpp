/// \file test_comparison.cpp
/// \brief The Table I comparison on a fixture world: statistics against a brute force
/// recomputation, the JSON layout of the issue, the markdown table, the figures; and the
/// `sfgmp compare` command end to end on a Hilbert map fitted to the fixture.

#include "fixtures/worlds.hpp"

#include "sfgmp/hilbert_map.hpp"
#include "sfgmp/io/map_file.hpp"
#include "sfgmp/experiments/comparison.hpp"
#include "sfgmp/io/csv.hpp"
#include "sfgmp/random.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#define STB_IMAGE_IMPLEMENTATION
#include <stb_image.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

namespace sfgmp::experiments {
namespace {

namespace fs = std::filesystem;

/// A fresh temporary folder per test.
fs::path tempDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() /
                       ("sfgmp_experiments_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

void writeText(const fs::path& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
}

std::string readText(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// Every planner on the wall world, two pairs, two repetitions.
class ComparisonTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    field_ = new test::GeometryField<2>(test::wallWorld2());
    ComparisonOptions<2> options;
    options.planners = {"sfgmp", "rrtstar", "prmstar", "rrtconnect", "rkhs"};
    options.repetitions = 2;
    options.budget = 0.25;
    options.seed = 3;
    pairs_ = {{Vec<2>(2, 2), Vec<2>(8, 2)}, {Vec<2>(2, 8.5), Vec<2>(8, 9)}};
    int calls = 0;
    double last = 0;
    comparison_ = new Comparison<2>(runComparison<2>(
        *field_, pairs_, options, [&](double f, const std::string& msg) {
          EXPECT_GE(f, last);
          EXPECT_FALSE(msg.empty());
          last = f;
          ++calls;
        }));
    EXPECT_EQ(calls, 2 * 2 * 5);
    EXPECT_DOUBLE_EQ(last, 1.0);
  }
  static void TearDownTestSuite() {
    delete comparison_;
    delete field_;
  }
  static test::GeometryField<2>* field_;
  static Comparison<2>* comparison_;
  static std::vector<StartGoal<2>> pairs_;
};
test::GeometryField<2>* ComparisonTest::field_ = nullptr;
Comparison<2>* ComparisonTest::comparison_ = nullptr;
std::vector<StartGoal<2>> ComparisonTest::pairs_;

TEST_F(ComparisonTest, EveryRunIsMeasuredByTheDenseMetric) {
  const Comparison<2>& c = *comparison_;
  ASSERT_EQ(c.pairs.size(), 2u);
  for (std::size_t i = 0; i < c.pairs.size(); ++i) {
    for (const auto& name : c.planners) {
      const auto& runs = c.pairs[i].runs.at(name);
      ASSERT_EQ(runs.size(), 2u) << name;
      std::set<std::uint64_t> seeds;
      for (const auto& run : runs) {
        seeds.insert(run.seed);
        if (run.path.rows() < 2) {
          EXPECT_FALSE(run.complete);
          continue;
        }
        const PathMetrics m = evaluatePath<2>(*field_, run.path, pairs_[i].start, pairs_[i].goal);
        EXPECT_DOUBLE_EQ(run.metrics.maxOccupancy, m.maxOccupancy) << name;
        EXPECT_DOUBLE_EQ(run.metrics.length, m.length) << name;
        EXPECT_EQ(run.metrics.success, m.success) << name;
        EXPECT_GT(run.seconds, 0) << name;
      }
      EXPECT_EQ(seeds.size(), 2u) << "repetitions must use different seeds";
    }
    // The OMPL baselines solve this easy world every time.
    for (const char* name : {"rrtstar", "prmstar", "rrtconnect"})
      EXPECT_DOUBLE_EQ(c.pairs[i].stats.at(name).successRate, 1.0) << name;
  }
  // SFGMP with the coarse start: the time includes the coarse path.
  for (const auto& pr : c.pairs)
    for (const auto& run : pr.runs.at("sfgmp")) {
      EXPECT_GT(run.coarseSeconds, 0);
      EXPECT_GE(run.seconds, run.coarseSeconds);
      EXPECT_FALSE(run.coarseFailed);
      EXPECT_FALSE(run.maxOccupancyTrace.empty());
    }
}

TEST_F(ComparisonTest, StatisticsMatchABruteForceRecomputation) {
  const Comparison<2>& c = *comparison_;
  for (const auto& name : c.planners) {
    std::vector<double> occ, len, time;
    int success = 0, runs = 0;
    for (const auto& pr : c.pairs)
      for (const auto& run : pr.runs.at(name)) {
        ++runs;
        time.push_back(run.seconds);
        const bool complete = run.path.rows() >= 2 && run.metrics.startError <= 1e-3 &&
                              run.metrics.goalError <= 1e-3;
        EXPECT_EQ(run.complete, complete);
        if (complete) {
          occ.push_back(run.metrics.maxOccupancy);
          len.push_back(run.metrics.length);
        }
        if (complete && run.metrics.maxOccupancy < 0.5) ++success;
      }
    const auto mean = [](const std::vector<double>& v) {
      double s = 0;
      for (double x : v) s += x;
      return s / v.size();
    };
    const auto sd = [&](const std::vector<double>& v) {
      const double m = mean(v);
      double s = 0;
      for (double x : v) s += (x - m) * (x - m);
      return std::sqrt(s / (v.size() - 1));
    };
    const PlannerStats& s = c.summary.at(name);
    EXPECT_EQ(s.runs, runs);
    EXPECT_EQ(s.runs, 4);
    EXPECT_DOUBLE_EQ(s.successRate, static_cast<double>(success) / runs) << name;
    EXPECT_NEAR(s.timeMean, mean(time), 1e-12);
    if (occ.size() >= 2) {
      EXPECT_NEAR(s.maxOccupancyMean, mean(occ), 1e-12) << name;
      EXPECT_NEAR(s.maxOccupancyStd, sd(occ), 1e-12) << name;
      EXPECT_NEAR(s.lengthMean, mean(len), 1e-12) << name;
      EXPECT_NEAR(s.lengthStd, sd(len), 1e-12) << name;
    } else if (occ.empty()) {
      EXPECT_TRUE(std::isnan(s.maxOccupancyMean)) << name;
    }
  }
}

TEST_F(ComparisonTest, JsonHasTheIssuesLayout) {
  const nlohmann::json j = nlohmann::json::parse(comparisonJson<2>(*comparison_));
  ASSERT_TRUE(j.is_object());
  EXPECT_EQ(j.size(), 2u);
  const std::set<std::string> statKeys = {"success_rate", "max_occupancy_mean",
                                          "max_occupancy_std", "length_mean",
                                          "length_std", "time_mean"};
  const auto checkStats = [&](const nlohmann::json& s, const PlannerStats& expected) {
    std::set<std::string> keys;
    for (const auto& [k, v] : s.items()) keys.insert(k);
    EXPECT_EQ(keys, statKeys);
    EXPECT_DOUBLE_EQ(s["success_rate"].get<double>(), expected.successRate);
    EXPECT_DOUBLE_EQ(s["time_mean"].get<double>(), expected.timeMean);
    if (std::isfinite(expected.lengthMean))
      EXPECT_DOUBLE_EQ(s["length_mean"].get<double>(), expected.lengthMean);
    else
      EXPECT_TRUE(s["length_mean"].is_null());
  };
  ASSERT_EQ(j["pairs"].size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    const auto& p = j["pairs"][i];
    EXPECT_EQ(p.size(), 3u);
    EXPECT_EQ(p["start"].get<std::vector<double>>(),
              (std::vector<double>{pairs_[i].start.x(), pairs_[i].start.y()}));
    EXPECT_EQ(p["goal"].get<std::vector<double>>(),
              (std::vector<double>{pairs_[i].goal.x(), pairs_[i].goal.y()}));
    EXPECT_EQ(p["results"].size(), 5u);
    for (const auto& name : comparison_->planners)
      checkStats(p["results"][name], comparison_->pairs[i].stats.at(name));
  }
  for (const auto& name : comparison_->planners)
    checkStats(j["summary"][name], comparison_->summary.at(name));
}

TEST_F(ComparisonTest, MarkdownTableHasTableIRows) {
  const std::string t = comparisonTable<2>(*comparison_);
  EXPECT_NE(t.find("| | SFGMP | RRT* | PRM* | RRT-Connect | RKHS |"), std::string::npos) << t;
  for (const char* row : {"| Maximum occupancy |", "| Path length [m] |", "| Success rate |",
                          "| Planning time, mean [s] |", "| Planning time, median [s] |"})
    EXPECT_NE(t.find(row), std::string::npos) << row;
  const PlannerStats& rrt = comparison_->summary.at("rrtstar");
  char expected[64];
  std::snprintf(expected, sizeof expected, "| %.2f ± %.2f |", rrt.lengthMean, rrt.lengthStd);
  EXPECT_NE(t.find(expected), std::string::npos) << expected;
  // One row per pair and planner.
  std::size_t rows = 0;
  for (std::size_t pos = 0; (pos = t.find("\n| 1 | (2, 8.5)", pos)) != std::string::npos; ++pos)
    ++rows;
  EXPECT_EQ(rows, 5u);
  // The fixture ran SFGMP, RRT* and PRM*: the pair-by-pair criteria are listed.
  EXPECT_NE(t.find("SFGMP against RRT* and PRM*, pair by pair"), std::string::npos) << t;
  EXPECT_NE(t.find("SFGMP succeeds in every run on every pair"), std::string::npos) << t;
}

TEST(SfgmpVersusBaselines, PairByPairCriteriaOnAHandMadeComparison) {
  // Three pairs: SFGMP dominates on 0; on 1 it is 3 % longer than RRT*; on 2 one run failed
  // and its occupancy is above PRM*'s.
  Comparison<2> c;
  c.planners = {"sfgmp", "rrtstar", "prmstar"};
  c.budget = 1.0;
  const auto stats = [](double success, double occ, double len) {
    PlannerStats s;
    s.successRate = success;
    s.maxOccupancyMean = occ;
    s.lengthMean = len;
    return s;
  };
  const double sfOcc[3] = {0.1, 0.1, 0.3}, sfLen[3] = {10, 10.3, 10}, sfOk[3] = {1, 1, 0.5};
  for (int k = 0; k < 3; ++k) {
    PairResult<2> pr;
    pr.stats["sfgmp"] = stats(sfOk[k], sfOcc[k], sfLen[k]);
    pr.stats["rrtstar"] = stats(1, 0.4, 10);
    pr.stats["prmstar"] = stats(1, 0.2, 11);
    for (double t : {0.01 * (k + 1), 0.05 * (k + 1)}) {
      RunRecord<2> run;
      run.seconds = t;
      run.coarseSeconds = t / 2;
      pr.runs["sfgmp"].push_back(run);
    }
    c.pairs.push_back(pr);
  }
  const auto v = sfgmpVersusBaselines<2>(c);
  ASSERT_TRUE(v.has_value());
  EXPECT_EQ(v->sfgmpMissingPairs, std::vector<std::size_t>{2});
  EXPECT_EQ(v->dominanceMissingPairs, (std::vector<std::size_t>{1, 2}));
  EXPECT_NEAR(v->dominatedFraction, 1.0 / 3, 1e-12);
  // Times 0.01, 0.05, 0.02, 0.10, 0.03, 0.15: median (0.03 + 0.05) / 2.
  EXPECT_NEAR(v->sfgmpMedianSeconds, 0.04, 1e-12);
  EXPECT_NEAR(v->sfgmpMeanCoarseSeconds, 0.18 / 6, 1e-12);
  EXPECT_FALSE(v->everyPair());
  EXPECT_FALSE(v->dominates());
  EXPECT_TRUE(v->fast());
  // A 4 % allowance lets pair 1 through.
  EXPECT_EQ(sfgmpVersusBaselines<2>(c, 1.04)->dominanceMissingPairs,
            std::vector<std::size_t>{2});
  // Without PRM* there is nothing to judge.
  c.planners = {"sfgmp", "rrtstar"};
  EXPECT_FALSE(sfgmpVersusBaselines<2>(c).has_value());
}

TEST_F(ComparisonTest, FigureDataHoldsTheRunsPathsTracesAndTheMapRaster) {
  const fs::path dir = tempDir("figures") / "out";
  FigureOptions fo;
  fo.pixelSize = 0.05;
  fo.overlayRuns = 1;
  const auto files = writeComparisonFigureData(*comparison_, *field_, dir.string(), fo);
  ASSERT_EQ(files.size(), 2u);
  // The raster covers the field's bounds at the pixel size: 10 m x 10 m at 0.05 m.
  int w = 0, h = 0, n = 0;
  unsigned char* px = stbi_load((dir / "map.png").string().c_str(), &w, &h, &n, 3);
  ASSERT_NE(px, nullptr);
  EXPECT_EQ(w, 200);
  EXPECT_EQ(h, 200);
  stbi_image_free(px);
  const nlohmann::json j = nlohmann::json::parse(readText(dir / "figures.json"));
  EXPECT_EQ(j["image"], "map.png");
  EXPECT_EQ(j["bounds"].get<std::vector<double>>(), (std::vector<double>{0, 0, 10, 10}));
  EXPECT_EQ(j["planners"].get<std::vector<std::string>>(), comparison_->planners);
  EXPECT_EQ(j["display_names"]["rrtstar"], "RRT*");
  ASSERT_EQ(j["pairs"].size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    const auto& pj = j["pairs"][i];
    for (const auto& name : comparison_->planners) {
      const auto& runs = comparison_->pairs[i].runs.at(name);
      const auto& q = pj["planners"][name];
      // overlayRuns = 1: the first run with a path, vertex by vertex.
      ASSERT_EQ(q["paths"].size(), 1u) << name;
      const PointSet<2>& path = runs[0].path;
      ASSERT_EQ(q["paths"][0].size(), static_cast<std::size_t>(path.rows())) << name;
      for (Eigen::Index k = 0; k < path.rows(); ++k) {
        EXPECT_EQ(q["paths"][0][k][0].get<double>(), path(k, 0));
        EXPECT_EQ(q["paths"][0][k][1].get<double>(), path(k, 1));
      }
      ASSERT_EQ(q["max_occupancy_traces"].size(), runs.size());
      for (std::size_t r = 0; r < runs.size(); ++r)
        EXPECT_EQ(q["max_occupancy_traces"][r].get<std::vector<double>>(),
                  runs[r].maxOccupancyTrace);
      const PlannerStats& st = comparison_->pairs[i].stats.at(name);
      EXPECT_EQ(q["runs"].get<int>(), st.runs);
      if (std::isfinite(st.lengthMean)) {
        EXPECT_EQ(q["length_mean"].get<double>(), st.lengthMean);
      }
    }
  }
  // SFGMP and RKHS record a trace, the OMPL planners none.
  EXPECT_FALSE(j["pairs"][0]["planners"]["sfgmp"]["max_occupancy_traces"][0].empty());
  EXPECT_TRUE(j["pairs"][0]["planners"]["rrtstar"]["max_occupancy_traces"][0].empty());
  fo.allPairs = false;
  writeComparisonFigureData(*comparison_, *field_, dir.string(), fo);
  EXPECT_EQ(nlohmann::json::parse(readText(dir / "figures.json"))["pairs"].size(), 1u);
  fo.overlayRuns = 0;
  EXPECT_THROW(writeComparisonFigureData(*comparison_, *field_, dir.string(), fo),
               InvalidArgument);
}

TEST(Comparison, RejectsBadOptionsAndPairsOutsideTheMap) {
  const auto field = test::wallWorld2();
  const std::vector<StartGoal<2>> ok = {{Vec<2>(2, 2), Vec<2>(8, 2)}};
  const auto bad = [&](auto mutate) {
    ComparisonOptions<2> o;
    mutate(o);
    EXPECT_THROW(runComparison<2>(field, ok, o), InvalidArgument);
  };
  bad([](ComparisonOptions<2>& o) { o.planners = {"sfgmp", "astar"}; });
  bad([](ComparisonOptions<2>& o) { o.planners = {"rrtstar", "rrtstar"}; });
  bad([](ComparisonOptions<2>& o) { o.planners.clear(); });
  bad([](ComparisonOptions<2>& o) { o.repetitions = 0; });
  bad([](ComparisonOptions<2>& o) { o.budget = -1; });
  ComparisonOptions<2> o;
  o.planners = {"rrtconnect"};
  o.repetitions = 1;
  try {
    runComparison<2>(field, {{Vec<2>(2, 2), Vec<2>(8, 2)}, {Vec<2>(2, 2), Vec<2>(12, 2)}}, o);
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("pair 1: goal (12, 2)"), std::string::npos) << e.what();
  }
  // An occupied start is a failed run, not an error.
  const auto c = runComparison<2>(field, {{Vec<2>(5, 3), Vec<2>(8, 2)}}, o);
  EXPECT_EQ(c.pairs[0].runs.at("rrtconnect")[0].status, PlannerStatus::InvalidStart);
  EXPECT_DOUBLE_EQ(c.summary.at("rrtconnect").successRate, 0.0);
  EXPECT_TRUE(std::isnan(c.summary.at("rrtconnect").lengthMean));
  EXPECT_NE(comparisonJson<2>(c).find("\"length_mean\":null"), std::string::npos);
}

TEST(Comparison, ThreeDimensionalPairs) {
  const auto field = test::wallWorld3();
  ComparisonOptions<3> o;
  o.planners = {"rrtconnect", "sfgmp"};
  o.repetitions = 1;
  o.budget = 0.3;
  const auto c = runComparison<3>(field, {{Vec<3>(2, 2, 5), Vec<3>(8, 2, 5)}}, o);
  EXPECT_DOUBLE_EQ(c.summary.at("rrtconnect").successRate, 1.0);
  const nlohmann::json j = nlohmann::json::parse(comparisonJson<3>(c));
  EXPECT_EQ(j["pairs"][0]["goal"].get<std::vector<double>>(), (std::vector<double>{8, 2, 5}));
  const fs::path dir = tempDir("pairs3");
  io::writePairs<3>({{Vec<3>(2, 2, 5), Vec<3>(8, 2, 5)}}, (dir / "p.csv").string());
  EXPECT_EQ(io::pairsDimension((dir / "p.csv").string()), 3);
  EXPECT_EQ(io::readPairs<3>((dir / "p.csv").string())[0].start, Vec<3>(2, 2, 5));
}

#ifdef SFGMP_CLI
/// Labelled points of the wall world as in the paper's §IV-A: occupied on the wall's boundary,
/// free outside it.
LabelledPoints<2> wallData() {
  const auto field = test::wallWorld2();
  Rng rng(9);
  std::vector<std::pair<Vec<2>, int>> pts;
  // Boundary of [4.6, 5.4] x [0, 7].
  for (double t = 0; t <= 1; t += 1.0 / 400) {
    pts.push_back({Vec<2>(4.6, 7 * t), 1});
    pts.push_back({Vec<2>(5.4, 7 * t), 1});
    pts.push_back({Vec<2>(4.6 + 0.8 * t, 7), 1});
  }
  while (pts.size() < 9000) {
    const Vec<2> x(rng.uniform(0, 10), rng.uniform(0, 10));
    if (field.signedDistance(x) > 0.1) pts.push_back({x, 0});
  }
  LabelledPoints<2> data;
  data.resize(static_cast<Eigen::Index>(pts.size()));
  for (std::size_t i = 0; i < pts.size(); ++i) {
    data.points.row(static_cast<Eigen::Index>(i)) = pts[i].first.transpose();
    data.labels[static_cast<Eigen::Index>(i)] = pts[i].second;
    data.scan[static_cast<Eigen::Index>(i)] = -1;
  }
  return data;
}

TEST(CompareCommand, RunsEndToEndAndWritesJsonTableAndFigures) {
  const fs::path dir = tempDir("cli");
  HilbertMapOptions hm;
  hm.margin = 0.5;
  const HilbertMap<2> map = HilbertMap<2>::fit(wallData(), hm);
  ASSERT_GT(map.occupancy(Vec<2>(5, 3)), 0.5);
  ASSERT_LT(map.occupancy(Vec<2>(2, 2)), 0.5);
  io::saveMap(map, (dir / "wall.hmap").string());
  writeText(dir / "pairs.csv", "start_x,start_y,goal_x,goal_y\n2,2,8,2\n2,8.5,8,9\n");
  const std::string cmd = std::string(SFGMP_CLI) + " compare " + (dir / "wall.hmap").string() +
                          " --pairs " + (dir / "pairs.csv").string() +
                          " --reps 2 --budget 0.2 --figures all --json -q --out " +
                          (dir / "out").string() + " > " + (dir / "stdout.json").string();
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  nlohmann::json j = nlohmann::json::parse(readText(dir / "stdout.json"));
  // Every command's JSON says how it went; the rest is the comparison, as in the file.
  EXPECT_EQ(j["success"], true);
  EXPECT_EQ(j["status"], "ok");
  j.erase("success");
  j.erase("status");
  ASSERT_EQ(j["pairs"].size(), 2u);
  for (const char* name : {"sfgmp", "rrtstar", "prmstar"}) {
    EXPECT_TRUE(j["summary"].contains(name)) << name;
    EXPECT_TRUE(j["pairs"][0]["results"].contains(name)) << name;
  }
  EXPECT_EQ(nlohmann::json::parse(readText(dir / "out" / "comparison.json")), j);
  EXPECT_NE(readText(dir / "out" / "table.md").find("| Maximum occupancy |"), std::string::npos);
  const nlohmann::json figures = nlohmann::json::parse(readText(dir / "out" / "figures.json"));
  EXPECT_EQ(figures["pairs"].size(), 2u);  // --figures all
  EXPECT_TRUE(fs::exists(dir / "out" / "map.png"));

  // Bad input: a clear error and a non-zero exit, nothing on stdout.
  writeText(dir / "bad.csv", "start_x,start_y,goal_x,goal_y\n2,2,8\n");
  const std::string badCmd = std::string(SFGMP_CLI) + " compare " +
                             (dir / "wall.hmap").string() + " --pairs " +
                             (dir / "bad.csv").string() + " -q 2> " +
                             (dir / "stderr.txt").string();
  EXPECT_NE(std::system(badCmd.c_str()), 0);
  EXPECT_NE(readText(dir / "stderr.txt").find("bad.csv:2:"), std::string::npos);
  const std::string unknown = std::string(SFGMP_CLI) + " compare " +
                              (dir / "wall.hmap").string() +
                              " --start 2,2 --goal 8,2 --planners sfgmp,dijkstra -q 2>/dev/null";
  EXPECT_EQ(WEXITSTATUS(std::system(unknown.c_str())), 2);

  // `sfgmp plan --init coarse`: SFGMP from the coarse RRT-Connect path, reproducible per seed.
  std::string first;
  for (int k = 0; k < 2; ++k) {
    const std::string plan = std::string(SFGMP_CLI) + " plan " + (dir / "wall.hmap").string() +
                             " --start 2,2 --goal 8,2 --init coarse --seed 4 --json -q > " +
                             (dir / "plan.json").string();
    const int rc = WEXITSTATUS(std::system(plan.c_str()));
    EXPECT_TRUE(rc == 0 || rc == 3) << rc;  // 3: computed but not collision-free
    const nlohmann::json p = nlohmann::json::parse(readText(dir / "plan.json"));
    EXPECT_TRUE(p["coarse_used"].get<bool>());
    EXPECT_EQ(p["coarse_status"], "exact_solution");
    EXPECT_GE(p["plan_seconds"].get<double>(), p["coarse_seconds"].get<double>());
    const std::string figures = p["length"].dump() + " " + p["max_occupancy"].dump();
    if (k == 0) first = figures;
    else EXPECT_EQ(figures, first);
  }
}
#endif

}  // namespace
}  // namespace sfgmp::experiments
