/// \file bench_soak.cpp
/// \brief Soak: N planning calls on one map, cycling SFGMP, RKHS and the OMPL baselines (RRT*,
/// PRM*, RRT-Connect), each call with its own seed and start-goal pair; prints the resident
/// memory (RSS) after every block of calls beside its baseline, the RSS after the warm-up
/// blocks, and the growth per 100 calls after warm-up (least squares). Beside the RSS, the bytes
/// the C heap has handed out and not taken back (glibc's mallinfo2: in-use chunks and mmapped
/// blocks): a leak or an unbounded cache grows both, while an RSS that grows over a flat heap is
/// the allocator's free-but-kept pages (fragmentation), not memory the program holds.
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

#include <malloc.h>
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

// Bytes of the C heap in use (allocated and not freed), glibc's mallinfo2.
double heapBytes() {
  const struct mallinfo2 m = mallinfo2();
  return static_cast<double>(m.uordblks) + static_cast<double>(m.hblkhd);
}

// Least-squares slope (bytes per call) of samples y[k] taken after (k + 1) * block calls,
// over k >= first; n receives the number of samples used.
double slopePerCall(const std::vector<double>& y, int block, int first, int& n) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  n = 0;
  for (std::size_t k = static_cast<std::size_t>(first); k < y.size(); ++k, ++n) {
    const double x = static_cast<double>((k + 1) * static_cast<std::size_t>(block));
    sx += x;
    sy += y[k];
    sxx += x * x;
    sxy += x * y[k];
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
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
  std::vector<double> rss, heap;  // after each block
  std::vector<int> successes(names.size(), 0), runs(names.size(), 0);
  const double before = residentBytes(), heapBefore = heapBytes();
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
    if ((c + 1) % block == 0) {
      rss.push_back(residentBytes());
      heap.push_back(heapBytes());
    }
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  // Growth after warm-up: least-squares slopes against calls over the later blocks.
  const double baseline = rss[static_cast<std::size_t>(warmup)];
  const double heapBaseline = heap[static_cast<std::size_t>(warmup)];
  int n = 0;
  const double slope = slopePerCall(rss, block, warmup, n);  // bytes per call
  const double heapSlope = slopePerCall(heap, block, warmup, n);

  std::printf("soak: %d planning calls on one map (%s), %.1f s\n", calls,
              [&] {
                std::string s;
                for (const auto& name : names) s += (s.empty() ? "" : ", ") + name;
                return s;
              }().c_str(),
              seconds);
  std::printf("%8s %10s %14s %11s %12s %14s %11s\n", "calls", "RSS (MiB)", "after warm-up",
              "difference", "heap (MiB)", "after warm-up", "difference");
  for (std::size_t k = 0; k < rss.size(); ++k)
    std::printf("%8zu %10.2f %14.2f %+11.2f %12.2f %14.2f %+11.2f\n",
                (k + 1) * static_cast<std::size_t>(block), mib(rss[k]), mib(baseline),
                mib(rss[k] - baseline), mib(heap[k]), mib(heapBaseline),
                mib(heap[k] - heapBaseline));
  std::printf("RSS before the first call %.2f MiB, after warm-up (%d calls) %.2f MiB, at the end "
              "%.2f MiB\n",
              mib(before), (warmup + 1) * block, mib(baseline), mib(rss.back()));
  std::printf("heap in use before the first call %.2f MiB, after warm-up %.2f MiB, at the end "
              "%.2f MiB\n",
              mib(heapBefore), mib(heapBaseline), mib(heap.back()));
  std::printf("growth after warm-up (least squares over %d blocks): RSS %+.1f KiB, heap in use "
              "%+.1f KiB per 100 calls\n",
              n, slope * 100 / 1024.0, heapSlope * 100 / 1024.0);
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
  j["heap_before_bytes"] = heapBefore;
  j["heap_after_warmup_bytes"] = heapBaseline;
  j["heap_end_bytes"] = heap.back();
  j["heap_growth_bytes_per_100_calls"] = heapSlope * 100;
  j["heap_per_block_bytes"] = heap;
  for (std::size_t i = 0; i < names.size(); ++i)
    j["exact_solutions"][names[i]] = {successes[i], runs[i]};
  bench::writeJson(jsonPath, j);
  std::cout << j.dump() << "\n";
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "N planning calls on one Hilbert map, cycling SFGMP, RKHS and the OMPL baselines; prints "
      "the RSS and the heap in use per block beside their values after warm-up, and their growth "
      "per 100 calls after warm-up.",
      "bench_soak"};
  int calls = 1000, block = 50, warmup = 2;
  std::string jsonPath;
  app.add_option("--calls", calls, "planning calls")->check(CLI::PositiveNumber);
  app.add_option("--block", block, "calls between two RSS samples")->check(CLI::PositiveNumber);
  app.add_option("--warmup", warmup, "blocks of warm-up")->check(CLI::NonNegativeNumber);
  app.add_option("--json", jsonPath, "also write the figures to this JSON file");
  return bench::run(app, argc, argv, [&] { soak(calls, block, warmup, jsonPath); });
}
