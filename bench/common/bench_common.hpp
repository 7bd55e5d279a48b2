#pragma once
/// \file bench_common.hpp
/// \brief What the benchmark programs share: the command line (CLI11: every benchmark answers
/// --help without running), the dataset folder (io::dataDir), JSON output, and the grid
/// shortest paths their start-goal pair pickers use.

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <chrono>
#include <functional>
#include <string>
#include <vector>

namespace sfgmp::bench {

/// \brief Adds `--data-dir DIR` to `app`; after parsing, `dir` holds the folder every tool uses
/// (the option, else $SFGMP_DATA, else ../shared/datasets; io::dataDir).
void addDataDir(CLI::App& app, std::string& dir);

/// \brief A benchmark's main: parses argv (--help prints the options and returns 0 without
/// running; a bad option prints CLI11's message and returns 2), then runs `body`; an exception
/// from it is printed as "NAME: error: WHAT" on stderr and returns 1.
int run(CLI::App& app, int argc, char** argv, const std::function<void()>& body);

/// \brief Writes `j` (indented) to `path` atomically; nothing when `path` is empty.
void writeJson(const std::string& path, const nlohmann::json& j);

/// \brief Seconds of the steady clock since t0.
double secondsSince(std::chrono::steady_clock::time_point t0);

/// \brief The 1, 5 and 15 minute load averages (/proc/loadavg), printed beside every timing
/// figure (timings on a shared machine are only comparable at similar load); empty when
/// unavailable.
std::vector<double> loadAverage();

/// \brief Load averages as text ("1.2 3.4 5.6"; "unknown" when unavailable), for tables; by
/// default the current ones.
std::string loadAverageText(const std::vector<double>& load = loadAverage());

/// \brief The largest resident set of this process so far (bytes; getrusage).
double peakResidentBytes();

/// \brief A grid of cells for shortest paths: row-major, nx x ny (x nz) cells of `cell` metres.
struct Grid {
  int nx = 0, ny = 0;       ///< cells per row, rows
  int nz = 1;               ///< layers (1: a 2D grid)
  double cell = 0.1;        ///< cell edge (m)
  std::vector<char> free;   ///< nx * ny * nz flags, cell (i, j, k) at (k * ny + j) * nx + i
};

/// \brief Dijkstra over the 8-connected (2D) or 26-connected (3D) free cells of `grid` from
/// cell `source`: the path length (m) to every cell, infinity where unreachable. With
/// `cornerCutting` false a diagonal step needs every cell it grazes free (in 2D both cells
/// beside it).
std::vector<double> gridDistances(const Grid& grid, int source, bool cornerCutting);

/// \brief A candidate start-goal pair of the pair pickers.
struct PairChoice {
  int a, b;         ///< candidate indices
  double geodesic;  ///< grid path length (m)
  double straight;  ///< straight-line distance (m)
};

/// \brief Appends up to `count` pairs of `pool` to `chosen`, greedily spread out: the first
/// maximises `firstScore(pair)`, each next one the smaller of its two endpoints' distances
/// (`distance(i, j)` between candidates i and j) to all endpoints chosen so far; ties go to the
/// longer pair, then to the earlier one in `pool`. A candidate is used at most once (`used`,
/// one flag per candidate, is updated). Returns how many pairs were added.
int pickSpread(const std::vector<PairChoice>& pool,
               const std::function<double(const PairChoice&)>& firstScore,
               const std::function<double(int, int)>& distance, int count, std::vector<char>& used,
               std::vector<PairChoice>& chosen);

}  // namespace sfgmp::bench
