/// \file test_cli_plan.cpp
/// \brief `sfgmp plan` and `sfgmp simulate` end to end: exit codes, JSON, files.

#include "fixtures/worlds.hpp"
#include "sfgmp/io/map_file.hpp"
#include "sfgmp/rkhs_planner.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

namespace sfgmp {
namespace {

namespace fs = std::filesystem;

struct CliRun {
  int code = -1;
  std::string out;
};

// Per process: ctest runs this binary's tests as parallel processes, which must not share
// their files.
fs::path scratch() {
  const fs::path dir =
      fs::path(::testing::TempDir()) / ("sfgmp_plan_cli_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir;
}

CliRun cli(const std::string& args) {
  const std::string cmd =
      std::string(SFGMP_CLI) + " " + args + " 2>" + (scratch() / "stderr.txt").string();
  CliRun r;
  FILE* pipe = popen(cmd.c_str(), "r");
  if (!pipe) return r;
  std::array<char, 4096> buf{};
  while (fgets(buf.data(), static_cast<int>(buf.size()), pipe)) r.out += buf.data();
  const int status = pclose(pipe);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

std::string lastStderr() {
  std::ifstream in(scratch() / "stderr.txt");
  return std::string(std::istreambuf_iterator<char>(in), {});
}

class PlanCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = scratch();
    fs::create_directories(dir_);
    io::saveMap(test::fixtureMap(), (dir_ / "world.hmap").string());
  }
  static std::string map() { return (dir_ / "world.hmap").string(); }
  static fs::path dir_;
};
fs::path PlanCli::dir_;

TEST_F(PlanCli, SuccessPrintsJsonAndWritesThePath) {
  const std::string csv = (dir_ / "path.csv").string();
  const CliRun r = cli("plan " + map() + " --start 0.7,2 --goal 5.3,2 --json -o " + csv);
  ASSERT_EQ(r.code, 0) << r.out << lastStderr();
  const auto j = nlohmann::json::parse(r.out);
  for (const char* key :
       {"success", "max_occupancy", "length", "plan_seconds", "iterations", "status"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_TRUE(j["success"].get<bool>());
  EXPECT_EQ(j["status"], "exact_solution");
  EXPECT_LT(j["max_occupancy"].get<double>(), 0.5);
  std::ifstream in(csv);
  std::string header, first;
  std::getline(in, header);
  std::getline(in, first);
  EXPECT_EQ(header, "x,y");
  EXPECT_EQ(first.substr(0, 3), "0.7");
}

TEST_F(PlanCli, PathInCollisionExitsThreeWithJson) {
  // No iterations from the straight line, which crosses the disc.
  const CliRun r = cli("plan " + map() +
                       " --start 0.7,2 --goal 5.3,2 --init straight --max-iterations 0 --json");
  EXPECT_EQ(r.code, 3);
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_FALSE(j["success"].get<bool>());
  EXPECT_GE(j["max_occupancy"].get<double>(), 0.5);
}

TEST_F(PlanCli, TheDefaultCallGoesRoundAnObstacleCrossedThroughItsCentre) {
  // The straight line crosses the disc through its centre: SFGMP from it stays stuck; the
  // default (--init auto) starts from the global stage's corridor and succeeds.
  const std::string blocked = (dir_ / "blocked.hmap").string();
  io::saveMap(test::centreBlockedMap(), blocked);
  const CliRun r = cli("plan " + blocked + " --start 0.7,2 --goal 5.3,2 --json");
  ASSERT_EQ(r.code, 0) << r.out << lastStderr();
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"], "exact_solution");
  EXPECT_EQ(j["init"]["requested"], "auto");
  EXPECT_EQ(j["init"]["used"], "global");
  EXPECT_GE(j["init"]["build_seconds"].get<double>(), 0.0);
  EXPECT_LT(j["init"]["start_max_occupancy"].get<double>(), 0.5);
  EXPECT_LT(j["max_occupancy"].get<double>(), 0.5);
  const CliRun line = cli("plan " + blocked + " --start 0.7,2 --goal 5.3,2 --init straight --json");
  EXPECT_EQ(line.code, 3) << line.out;
  EXPECT_EQ(nlohmann::json::parse(line.out)["init"]["used"], "straight");
}

TEST_F(PlanCli, RkhsPlannerFindsTheCollisionFreePath) {
  // RKHS is deterministic: with N = 50 support points it bends round the disc on this map (as
  // on the §IV-A world, Fig. 3), so it exits 0 with the same figures as RkhsPlanner itself.
  const CliRun r = cli("plan " + map() + " --start 0.7,2 --goal 5.3,2 --planner rkhs --json");
  ASSERT_EQ(r.code, 0) << r.out << lastStderr();
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["planner"], "rkhs");
  EXPECT_EQ(j["support"], 50);
  EXPECT_EQ(j["status"], "exact_solution");
  EXPECT_TRUE(j["success"].get<bool>());
  RkhsPlanner<2> planner(test::fixtureMap());
  const RkhsResult<2> direct = planner.solve(Vec<2>(0.7, 2), Vec<2>(5.3, 2));
  EXPECT_EQ(j["iterations"].get<int>(), direct.iterations);
  EXPECT_NEAR(j["max_occupancy"].get<double>(), direct.metrics.maxOccupancy, 1e-12);
  EXPECT_NEAR(j["length"].get<double>(), direct.metrics.length, 1e-9);
}

TEST_F(PlanCli, BadStartsAreClearErrorsWithOneJsonObject) {
  // Every outcome prints one JSON object with success, status and error: an occupied end or a
  // point outside the map is an input error (1), a malformed point a command-line error (2).
  struct Case {
    std::string args, message, status;
    int code;
  };
  for (const Case& c :
       {Case{"--start 3.55,2.25 --goal 5.3,2", "inside an obstacle", "invalid_start", 1},
        Case{"--start 0.7,2 --goal 3.55,2.25", "goal", "invalid_goal", 1},
        Case{"--start 70,2 --goal 5.3,2", "outside the map", "error", 1},
        Case{"--start nan,2 --goal 5.3,2", "finite", "usage_error", 2},
        Case{"--start x,y --goal 5.3,2", "x,y", "usage_error", 2},
        Case{"--start 1,2,3 --goal 5.3,2", "2D", "usage_error", 2}}) {
    const CliRun r = cli("plan " + map() + " " + c.args + " --json");
    EXPECT_EQ(r.code, c.code) << c.args;
    ASSERT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << c.args << ": " << r.out;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_FALSE(j["success"].get<bool>()) << c.args;
    EXPECT_EQ(j["status"], c.status) << c.args;
    EXPECT_NE(j["error"].get<std::string>().find(c.message), std::string::npos) << c.args;
    const std::string err = lastStderr();
    EXPECT_NE(err.find(c.message), std::string::npos) << c.args << ": " << err;
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
  }
  // An occupied start: the JSON's max_occupancy is the map's occupancy there, as in Python.
  const CliRun r = cli("plan " + map() + " --start 3.55,2.25 --goal 5.3,2 --json");
  const auto j = nlohmann::json::parse(r.out);
  const double p = io::loadMapAs<2>(map()).occupancy(Vec<2>(3.55, 2.25));
  EXPECT_GE(p, 0.5);
  EXPECT_DOUBLE_EQ(j["max_occupancy"].get<double>(), p);
  EXPECT_EQ(cli("plan " + (dir_ / "missing.hmap").string() + " --start 1,1 --goal 2,2").code, 1);
}

TEST(SimulateCli, WritesJsonTableAndTheMapImages) {
  const fs::path out = fs::path(::testing::TempDir()) / "sfgmp_simulate_cli";
  fs::remove_all(out);
  const CliRun r = cli("simulate --seeds 1 --json -q --out " + out.string());
  ASSERT_EQ(r.code, 0) << lastStderr();
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["sfgmp_seeds"], 1);
  for (const char* f : {"simulation.json", "simulation.md"}) EXPECT_TRUE(fs::exists(out / f)) << f;
  const auto full = nlohmann::json::parse(std::ifstream(out / "simulation.json"));
  EXPECT_EQ(full["rkhs_hilbert_map"].size(), 4u);
  // The images the figures are drawn on are there, named by the JSON; every run has its path.
  for (const char* image : {"hilbert_map", "cost_field"})
    EXPECT_TRUE(fs::exists(out / full["images"][image].get<std::string>())) << image;
  for (const auto& run : full["sfgmp"]) EXPECT_GE(run["path"].size(), 2u);
  EXPECT_EQ(full["sfgmp"][0]["trace"]["iteration"].size(),
            full["sfgmp"][0]["trace"]["max_occupancy"].size());
}

}  // namespace
}  // namespace sfgmp
