/// \file bench_common.cpp
/// \brief What the benchmark programs share (see bench_common.hpp).

#include "bench_common.hpp"

#include "sfgmp/io/atomic_file.hpp"
#include "sfgmp/io/paths.hpp"

#include <sys/resource.h>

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

std::string loadAverageText() {
  const std::vector<double> load = loadAverage();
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
  const double diag = std::sqrt(2.0) * g.cell;
  while (!open.empty()) {
    const auto [d, c] = open.top();
    open.pop();
    if (d > dist[static_cast<std::size_t>(c)]) continue;
    const int cx = c % g.nx, cy = c / g.nx;
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        if (dx == 0 && dy == 0) continue;
        const int x = cx + dx, y = cy + dy;
        if (x < 0 || y < 0 || x >= g.nx || y >= g.ny) continue;
        const int n = y * g.nx + x;
        if (!g.free[static_cast<std::size_t>(n)]) continue;
        if (!cornerCutting && dx != 0 && dy != 0 &&
            (!g.free[static_cast<std::size_t>(cy * g.nx + x)] ||
             !g.free[static_cast<std::size_t>(y * g.nx + cx)]))
          continue;
        const double nd = d + (dx != 0 && dy != 0 ? diag : g.cell);
        if (nd < dist[static_cast<std::size_t>(n)]) {
          dist[static_cast<std::size_t>(n)] = nd;
          open.push({nd, n});
        }
      }
  }
  return dist;
}

}  // namespace sfgmp::bench
