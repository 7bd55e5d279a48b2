/// \file bench_common.cpp
/// \brief What the benchmark programs share (see bench_common.hpp).

#include "bench_common.hpp"

#include "sfgmp/io/atomic_file.hpp"
#include "sfgmp/io/paths.hpp"

#include <sys/resource.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <fstream>
#include <limits>
#include <queue>

namespace sfgmp::bench {

void addDataDir(CLI::App& app, std::string& dir) {
  app.add_option("--data-dir", dir, "Dataset folder (default: $SFGMP_DATA, else ../shared/datasets)");
  app.parse_complete_callback([&dir] { dir = io::dataDir(dir); });
}

int run(CLI::App& app, int argc, char** argv, const std::function<void()>& body) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);  // prints the help (code 0) or the error
    return code == 0 ? 0 : 2;
  }
  try {
    body();
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: error: %s\n", app.get_name().c_str(), e.what());
    return 1;
  }
}

double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::string loadAverageText(const std::vector<double>& load) {
  if (load.size() != 3) return "unknown";
  char text[64];
  std::snprintf(text, sizeof text, "%.2f %.2f %.2f", load[0], load[1], load[2]);
  return text;
}

double peakResidentBytes() {
  rusage u{};
  if (getrusage(RUSAGE_SELF, &u) != 0) return 0;
  return static_cast<double>(u.ru_maxrss) * 1024.0;  // Linux reports kilobytes
}

void writeJson(const std::string& path, const nlohmann::json& j) {
  if (!path.empty()) io::writeFileAtomic(path, j.dump(2) + "\n");
}

std::vector<double> loadAverage() {
  std::ifstream in("/proc/loadavg");
  std::vector<double> load(3);
  if (!(in >> load[0] >> load[1] >> load[2])) return {};
  return load;
}

std::vector<double> gridDistances(const Grid& g, int source, bool cornerCutting) {
  std::vector<double> dist(g.free.size(), std::numeric_limits<double>::infinity());
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  dist[static_cast<std::size_t>(source)] = 0;
  open.push({0.0, source});
  const double step[4] = {0, g.cell, std::sqrt(2.0) * g.cell, std::sqrt(3.0) * g.cell};
  const int dzMax = g.nz > 1 ? 1 : 0;
  auto isFree = [&](int x, int y, int z) {
    return g.free[static_cast<std::size_t>((z * g.ny + y) * g.nx + x)] != 0;
  };
  while (!open.empty()) {
    const auto [d, c] = open.top();
    open.pop();
    if (d > dist[static_cast<std::size_t>(c)]) continue;
    const int cx = c % g.nx, cy = (c / g.nx) % g.ny, cz = c / (g.nx * g.ny);
    for (int dz = -dzMax; dz <= dzMax; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int axes = (dx != 0) + (dy != 0) + (dz != 0);
          if (axes == 0) continue;
          const int x = cx + dx, y = cy + dy, z = cz + dz;
          if (x < 0 || y < 0 || z < 0 || x >= g.nx || y >= g.ny || z >= g.nz) continue;
          if (!isFree(x, y, z)) continue;
          // Without corner cutting a diagonal step needs every cell it grazes free: those
          // reached by taking only some of its axes.
          bool grazesObstacle = false;
          if (!cornerCutting && axes > 1)
            for (int mask = 1; mask < 7 && !grazesObstacle; ++mask) {
              const int sx = (mask & 1) ? dx : 0, sy = (mask & 2) ? dy : 0, sz = (mask & 4) ? dz : 0;
              const int sub = (sx != 0) + (sy != 0) + (sz != 0);
              if (sub == 0 || sub == axes) continue;  // no move, or the step itself
              grazesObstacle = !isFree(cx + sx, cy + sy, cz + sz);
            }
          if (grazesObstacle) continue;
          const int n = (z * g.ny + y) * g.nx + x;
          const double nd = d + step[axes];
          if (nd < dist[static_cast<std::size_t>(n)]) {
            dist[static_cast<std::size_t>(n)] = nd;
            open.push({nd, n});
          }
        }
  }
  return dist;
}

int pickSpread(const std::vector<PairChoice>& pool,
               const std::function<double(const PairChoice&)>& firstScore,
               const std::function<double(int, int)>& distance, int count, std::vector<char>& used,
               std::vector<PairChoice>& chosen) {
  int picked = 0;
  while (picked < count) {
    const PairChoice* best = nullptr;
    double bestScore = -1;
    for (const auto& c : pool) {
      if (used[static_cast<std::size_t>(c.a)] || used[static_cast<std::size_t>(c.b)]) continue;
      double score;
      if (picked == 0) {
        score = firstScore(c);
      } else {
        double da = INFINITY, db = INFINITY;
        for (const auto& e : chosen)
          for (int end : {e.a, e.b}) {
            da = std::min(da, distance(c.a, end));
            db = std::min(db, distance(c.b, end));
          }
        score = std::min(da, db);
      }
      if (!best || score > bestScore + 1e-12 ||
          (std::abs(score - bestScore) <= 1e-12 && c.geodesic > best->geodesic)) {
        best = &c;
        bestScore = score;
      }
    }
    if (!best) break;
    used[static_cast<std::size_t>(best->a)] = used[static_cast<std::size_t>(best->b)] = 1;
    chosen.push_back(*best);
    ++picked;
  }
  return picked;
}

}  // namespace sfgmp::bench
