/// \file bench_soak.cpp
/// \brief Soak: N planning calls on one map, cycling SFGMP, RKHS and the OMPL baselines (RRT*,
/// PRM*, RRT-Connect), each call with its own seed and start-goal pair; prints the resident
/// memory (RSS) after every block of calls beside its baseline, the RSS after the warm-up
/// blocks, and the growth per 100 calls after warm-up (least squares). A leak or an unbounded
/// cache shows as a positive slope; flat memory as a slope near 0.
///
///   bench_soak [--calls N (1000)] [--block B (50)] [--warmup W blocks (2)] [--json FILE]
///
/// The map: a Hilbert map fitted on the simulation study's world (§IV-A, seed 1); pairs are
/// drawn in its free space. Deterministic (every random choice is seeded).

#include "bench_common.hpp"
#include "sfgmp/hilbert_map.hpp"
#include "sfgmp/rkhs_planner.hpp"
#include "sfgmp/sfgmp_planner.hpp"
#include "sfgmp/world.hpp"
#if SFGMP_BENCH_WITH_OMPL
#include "sfgmp/ompl/baselines.hpp"
#endif

#include <nlohmann/json.hpp>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <random>
#include <string>
#include <vector>

using namespace sfgmp;

namespace {

// Resident set size of this process (bytes), from /proc/self/statm.
double residentBytes() {
  std::ifstream statm("/proc/self/statm");
  long size = 0, resident = 0;
  statm >> size >> resident;
  return static_cast<double>(resident) * static_cast<double>(sysconf(_SC_PAGESIZE));
}

double mib(double bytes) { return bytes / (1024.0 * 1024.0); }

void soak(int calls, int block, int warmup, const std::string& jsonPath) {
  if (calls / block <= warmup + 1)
    throw InvalidArgument("need more than warmup + 1 blocks of calls");
  WorldOptions<2> wo;
  wo.seed = 1;
  const World<2> world = randomWorld(wo);
  WorldSamplingOptions so;
  so.seed = 1;
  HilbertMapOptions ho;
  ho.gamma = 10.0;
  ho.spacing = 0.2;
  ho.epochs = 3;
  const HilbertMap<2> map = HilbertMap<2>::fit(sampleTrainingData(world, so), ho);

  // Start-goal pairs in free space (p < 0.2), drawn once.
  std::mt19937_64 rng(7);
  const Box<2> b = map.bounds();
  std::uniform_real_distribution<double> ux(b.lo.x() + 0.5, b.hi.x() - 0.5),
      uy(b.lo.y() + 0.5, b.hi.y() - 0.5);
  auto freePoint = [&] {
    for (;;) {
      const Vec<2> p(ux(rng), uy(rng));
      if (map.occupancy(p) < 0.2) return p;
    }
  };
  std::vector<std::pair<Vec<2>, Vec<2>>> pairs;
  for (int i = 0; i < 64; ++i) pairs.emplace_back(freePoint(), freePoint());

  std::vector<std::string> names = {"sfgmp", "rkhs"};
#if SFGMP_BENCH_WITH_OMPL
  names.insert(names.end(), {"rrtstar", "prmstar", "rrtconnect"});
#endif
  std::vector<double> rss;  // after each block
  std::vector<int> successes(names.size(), 0), runs(names.size(), 0);
  const double before = residentBytes();
  const auto t0 = std::chrono::steady_clock::now();
  for (int c = 0; c < calls; ++c) {
    const std::size_t which = static_cast<std::size_t>(c) % names.size();
    const auto& [start, goal] = pairs[static_cast<std::size_t>(c) % pairs.size()];
    const std::uint64_t seed = static_cast<std::uint64_t>(c) + 1;
    PlannerStatus status = PlannerStatus::NoSolution;
    if (names[which] == "sfgmp") {
      SfgmpOptions<2> o;
      o.seed = seed;
      o.maxIterations = 150;
      status = SfgmpPlanner<2>(map, o).solve(start, goal).status;
    } else if (names[which] == "rkhs") {
      RkhsOptions<2> o;
      o.maxIterations = 150;
      status = RkhsPlanner<2>(map, o).solve(start, goal).status;
    }
#if SFGMP_BENCH_WITH_OMPL
    else {
      ompl::OmplOptions<2> o;
      o.seed = static_cast<std::uint32_t>(seed);
      o.timeBudget = 10.0;
      o.maxIterations = 1500;
      status = ompl::OmplPlanner<2>(map, ompl::plannerKindFromString(names[which]), o)
                   .solve(start, goal)
                   .status;
    }
#endif
    ++runs[which];
    if (status == PlannerStatus::ExactSolution) ++successes[which];
    if ((c + 1) % block == 0) rss.push_back(residentBytes());
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  // Growth after warm-up: least-squares slope of RSS against calls over the later blocks.
  const double baseline = rss[static_cast<std::size_t>(warmup)];
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int n = 0;
  for (std::size_t k = static_cast<std::size_t>(warmup); k < rss.size(); ++k, ++n) {
    const double x = static_cast<double>((k + 1) * static_cast<std::size_t>(block));
    sx += x;
    sy += rss[k];
    sxx += x * x;
    sxy += x * rss[k];
  }
  const double slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);  // bytes per call

  std::printf("soak: %d planning calls on one map (%s), %.1f s\n", calls,
              [&] {
                std::string s;
                for (const auto& name : names) s += (s.empty() ? "" : ", ") + name;
                return s;
              }().c_str(),
              seconds);
  std::printf("%8s %12s %22s %14s\n", "calls", "RSS (MiB)", "after warm-up (MiB)", "difference");
  for (std::size_t k = 0; k < rss.size(); ++k)
    std::printf("%8zu %12.2f %22.2f %+14.2f\n", (k + 1) * static_cast<std::size_t>(block),
                mib(rss[k]), mib(baseline), mib(rss[k] - baseline));
  std::printf("RSS before the first call %.2f MiB, after warm-up (%d calls) %.2f MiB, at the end "
              "%.2f MiB\n",
              mib(before), (warmup + 1) * block, mib(baseline), mib(rss.back()));
  std::printf("growth after warm-up: %+.1f KiB per 100 calls (least squares over %d blocks)\n",
              slope * 100 / 1024.0, n);
  for (std::size_t i = 0; i < names.size(); ++i)
    std::printf("  %-10s %4d calls, %4d exact solutions\n", names[i].c_str(), runs[i],
                successes[i]);

  nlohmann::json j;
  j["calls"] = calls;
  j["block"] = block;
  j["planners"] = names;
  j["seconds"] = seconds;
  j["rss_before_bytes"] = before;
  j["rss_after_warmup_bytes"] = baseline;
  j["rss_end_bytes"] = rss.back();
  j["growth_bytes_per_100_calls"] = slope * 100;
  j["rss_per_block_bytes"] = rss;
  for (std::size_t i = 0; i < names.size(); ++i)
    j["exact_solutions"][names[i]] = {successes[i], runs[i]};
  bench::writeJson(jsonPath, j);
  std::cout << j.dump() << "\n";
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "N planning calls on one Hilbert map, cycling SFGMP, RKHS and the OMPL baselines; prints "
      "the RSS per block beside the RSS after warm-up, and the growth per 100 calls after "
      "warm-up.",
      "bench_soak"};
  int calls = 1000, block = 50, warmup = 2;
  std::string jsonPath;
  app.add_option("--calls", calls, "planning calls")->check(CLI::PositiveNumber);
  app.add_option("--block", block, "calls between two RSS samples")->check(CLI::PositiveNumber);
  app.add_option("--warmup", warmup, "blocks of warm-up")->check(CLI::NonNegativeNumber);
  app.add_option("--json", jsonPath, "also write the figures to this JSON file");
  return bench::run(app, argc, argv, [&] { soak(calls, block, warmup, jsonPath); });
}
