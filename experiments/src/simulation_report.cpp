/// \file simulation_report.cpp
/// \brief The simulation study's report: JSON, the markdown table and the figures (see
/// simulation.hpp).

#include "sfgmp/experiments/simulation.hpp"

#include "sfgmp/io/render.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace sfgmp::experiments {
namespace {

nlohmann::json metricsJson(const PathMetrics& m) {
  nlohmann::json j = {{"success", m.success},
                      {"max_occupancy", m.maxOccupancy},
                      {"length", m.length},
                      {"start_error", m.startError},
                      {"goal_error", m.goalError}};
  j["min_clearance"] = std::isnan(m.minClearance) ? nlohmann::json(nullptr)
                                                   : nlohmann::json(m.minClearance);
  return j;
}

nlohmann::json runJson(const SimulationRun& r) {
  nlohmann::json j = {{"planner", r.planner},
                      {"field", r.field},
                      {"status", toString(r.result.status)},
                      {"iterations", r.result.iterations},
                      {"plan_seconds", r.result.planSeconds},
                      {"on_planning_field", metricsJson(r.result.metrics)},
                      {"on_hilbert_map", metricsJson(r.onMap)},
                      {"success", r.success()}};
  if (r.planner == "rkhs") j["support"] = r.support;
  if (r.planner == "sfgmp") j["seed"] = r.seed;
  return j;
}

std::string fixed(double v, int digits = 3) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

// Obstacle outlines (dashed white) over a map image.
void drawWorld(io::MapImage& image, const World<2>& w) {
  const double pi = 3.14159265358979323846;
  auto dashed = [&](const PointSet<2>& loop) {
    for (Eigen::Index i = 0; i + 1 < loop.rows(); i += 2) {
      PointSet<2> seg(2, 2);
      seg.row(0) = loop.row(i);
      seg.row(1) = loop.row(i + 1);
      io::drawPolyline(image, seg, {255, 255, 255}, 1.0, 0.8);
    }
  };
  for (const auto& d : w.discs) {
    const int n = 72;
    PointSet<2> loop(n + 1, 2);
    for (int i = 0; i <= n; ++i)
      loop.row(i) =
          (d.centre + d.radius * Vec<2>(std::cos(2 * pi * i / n), std::sin(2 * pi * i / n)))
              .transpose();
    dashed(loop);
  }
  for (const auto& b : w.boxes) {
    const Vec<2> c[4] = {b.centre + Vec<2>(-b.halfSize[0], -b.halfSize[1]),
                         b.centre + Vec<2>(b.halfSize[0], -b.halfSize[1]),
                         b.centre + Vec<2>(b.halfSize[0], b.halfSize[1]),
                         b.centre + Vec<2>(-b.halfSize[0], b.halfSize[1])};
    const int per = 12;
    PointSet<2> loop(4 * per + 1, 2);
    for (int k = 0; k < 4; ++k)
      for (int i = 0; i < per; ++i)
        loop.row(k * per + i) = (c[k] + (c[(k + 1) % 4] - c[k]) * (double(i) / per)).transpose();
    loop.row(4 * per) = c[0].transpose();
    dashed(loop);
  }
}

void markers(io::MapImage& image, const World<2>& w, io::Rgb colour = {255, 0, 0}) {
  io::drawMarker(image, w.start, io::Marker::Star, colour, 13);
  io::drawMarker(image, w.goal, io::Marker::Pentagon, colour, 13);
}

}  // namespace

std::string simulationJson(const SimulationReport& r) {
  const SimulationOptions& o = r.options;
  nlohmann::json j;
  j["world"] = {{"seed", o.world.seed},
                {"obstacles", r.world.obstacles()},
                {"start", {r.world.start[0], r.world.start[1]}},
                {"goal", {r.world.goal[0], r.world.goal[1]}}};
  j["map"] = {{"training_points", r.data.size()},
              {"fit_seconds", r.fitSeconds},
              {"agreement", r.mapAgreement}};
  j["rkhs_cost_field"] = runJson(r.rkhsCost);
  j["rkhs_hilbert_map"] = nlohmann::json::array();
  for (const auto& run : r.rkhsMap) j["rkhs_hilbert_map"].push_back(runJson(run));
  j["sfgmp"] = nlohmann::json::array();
  for (const auto& run : r.sfgmp) j["sfgmp"].push_back(runJson(run));
  j["sfgmp_successes"] = r.sfgmpSuccesses;
  j["sfgmp_seeds"] = static_cast<int>(r.sfgmp.size());
  j["sfgmp_mean_path"] = metricsJson(r.sfgmpMeanPathMetrics);
  j["sfgmp_mean_max_occupancy"] = r.sfgmpMeanMaxOccupancy;
  j["rkhs_hilbert_map_successes"] = r.rkhsMapSuccesses;
  return j.dump(2) + "\n";
}

std::string simulationTable(const SimulationReport& r) {
  const SimulationOptions& o = r.options;
  std::ostringstream s;
  s << "# Simulation study (§IV-A)\n\n"
    << "World: " << r.world.obstacles() << " obstacles in " << fixed(r.world.bounds.size()[0], 0)
    << " m x " << fixed(r.world.bounds.size()[1], 0) << " m (world seed " << o.world.seed
    << "), start (" << fixed(r.world.start[0], 1) << ", " << fixed(r.world.start[1], 1)
    << "), goal (" << fixed(r.world.goal[0], 1) << ", " << fixed(r.world.goal[1], 1) << "). "
    << "Hilbert map: " << r.data.size() << " training points, fitted in "
    << fixed(r.fitSeconds, 3) << " s, agrees with the geometry on "
    << fixed(100 * r.mapAgreement, 1) << " % of the grid.\n\n"
    << "Success = max occupancy on the Hilbert map < 0.5 with the ends at start and goal; "
       "clearance from the true geometry.\n\n"
    << "| run | planned on | success | max occupancy (map) | length (m) | min clearance (m) | "
       "iterations | time (ms) |\n"
    << "|---|---|---|---:|---:|---:|---:|---:|\n";
  auto row = [&](const std::string& name, const SimulationRun& run) {
    s << "| " << name << " | " << run.field << " | " << (run.success() ? "yes" : "no") << " | "
      << fixed(run.onMap.maxOccupancy) << " | " << fixed(run.onMap.length, 2) << " | "
      << fixed(run.onMap.minClearance, 3) << " | " << run.result.iterations << " | "
      << fixed(run.result.planSeconds * 1e3, 1) << " |\n";
  };
  row("RKHS N=" + std::to_string(r.rkhsCost.support) + " (Fig. 1; never inside an obstacle: " +
          (r.rkhsCost.result.metrics.success ? "yes" : "no") + ")",
      r.rkhsCost);
  for (const auto& run : r.rkhsMap) row("RKHS N=" + std::to_string(run.support) + " (Fig. 3)", run);
  for (const auto& run : r.sfgmp) row("SFGMP seed " + std::to_string(run.seed) + " (Fig. 4)", run);
  s << "\nSFGMP: " << r.sfgmpSuccesses << "/" << r.sfgmp.size()
    << " seeds succeed; the mean path has max occupancy "
    << fixed(r.sfgmpMeanPathMetrics.maxOccupancy) << " and length "
    << fixed(r.sfgmpMeanPathMetrics.length, 2) << " m.\n";
  s << "RKHS on the Hilbert map: " << r.rkhsMapSuccesses << "/" << r.rkhsMap.size()
    << " support sizes succeed; RKHS on the cost field: "
    << (r.rkhsCost.result.metrics.success ? "collision-free" : "in collision") << " (on the map: "
    << (r.rkhsCost.success() ? "success" : "not a success") << ").\n";
  return s.str();
}

std::vector<std::string> writeSimulationFigures(const SimulationReport& r,
                                                const std::string& dir) {
  const SimulationOptions& o = r.options;
  std::vector<std::string> written;
  const auto png = [&](const io::Image& image, const std::string& name) {
    io::writePng(image, dir + "/" + name);
    written.push_back(dir + "/" + name);
  };
  io::RenderOptions ro;
  ro.pixelSize = 0.02;
  const io::Rgb cyan = {0, 255, 255};
  {  // Fig. 1: RKHS on the precomputed cost field.
    const DistanceCostField<2> cost(r.world, o.cost);
    ro.title = "Fig. 1: RKHS (N=" + std::to_string(r.rkhsCost.support) +
               ") on the cost field (Eq. 19): iterates (white) and final path (cyan)";
    io::MapImage img = io::renderOccupancy(cost, r.world.bounds, ro);
    drawWorld(img, r.world);
    for (const auto& p : r.rkhsCostSnapshots) io::drawPolyline(img, p, {255, 255, 255}, 1.0, 0.5);
    if (hasPath(r.rkhsCost.result.status)) io::drawPolyline(img, r.rkhsCost.result.path, cyan, 2.5);
    markers(img, r.world);
    png(img.image, "fig1_rkhs_cost_field.png");
  }
  {  // Fig. 2: the Hilbert map with its training data.
    ro.title = "Fig. 2: Hilbert map of the world (training points: occupied red, free blue)";
    io::MapImage img = io::renderOccupancy(*r.map, r.world.bounds, ro);
    io::drawPoints(img, r.data.points, &r.data.labels, {255, 0, 0}, 1, 0.5);
    drawWorld(img, r.world);
    markers(img, r.world);
    png(img.image, "fig2_hilbert_map.png");
  }
  {  // Fig. 3: RKHS on the Hilbert map, one panel per support size.
    std::vector<io::MapImage> panels;
    for (const auto& run : r.rkhsMap) {
      io::RenderOptions pr = ro;
      pr.colourBar = false;
      pr.title = "N=" + std::to_string(run.support) + ": " + (run.success() ? "success" : "fails") +
                 ", max p " + fixed(run.onMap.maxOccupancy, 2);
      io::MapImage img = io::renderOccupancy(*r.map, r.world.bounds, pr);
      drawWorld(img, r.world);
      if (hasPath(run.result.status)) io::drawPolyline(img, run.result.path, cyan, 2.5);
      markers(img, r.world, cyan);
      panels.push_back(std::move(img));
    }
    if (!panels.empty()) {
      int width = 0, height = 0;
      for (const auto& p : panels) {
        width += p.image.width;
        height = std::max(height, p.image.height);
      }
      io::Image all(width, height + 36);
      io::drawText(all, 8, 6, "Fig. 3: RKHS (Marinho et al. 2016) on the Hilbert map", {0, 0, 0},
                   2);
      int x0 = 0;
      for (const auto& p : panels) {
        for (int y = 0; y < p.image.height; ++y)
          for (int x = 0; x < p.image.width; ++x) {
            const auto* px = &p.image.pixels[3 * (static_cast<std::size_t>(y) * p.image.width + x)];
            all.set(x0 + x, y + 36, {px[0], px[1], px[2]});
          }
        x0 += p.image.width;
      }
      png(all, "fig3_rkhs_hilbert_map.png");
    }
  }
  {  // Fig. 4a: SFGMP paths over the seeds and their mean.
    ro.title = "Fig. 4a: SFGMP on the Hilbert map, " + std::to_string(r.sfgmp.size()) +
               " seeds (thin) and their mean (thick); " + std::to_string(r.sfgmpSuccesses) +
               " succeed";
    io::MapImage img = io::renderOccupancy(*r.map, r.world.bounds, ro);
    drawWorld(img, r.world);
    for (const auto& run : r.sfgmp)
      if (hasPath(run.result.status))
        io::drawPolyline(img, run.result.path, {255, 255, 255}, 1.0, 0.6);
    if (r.sfgmpMeanPath.rows() >= 2) io::drawPolyline(img, r.sfgmpMeanPath, cyan, 3.0);
    markers(img, r.world, cyan);
    png(img.image, "fig4a_sfgmp_paths.png");
  }
  {  // Fig. 4b: convergence of the max occupancy along the path.
    io::LinePlot plot;
    plot.title = "Fig. 4b: SFGMP convergence (mean over " + std::to_string(r.sfgmp.size()) +
                 " seeds)";
    plot.xLabel = "iteration";
    plot.yLabel = "max occupancy along the path";
    plot.fixYRange = true;
    plot.yMin = 0;
    plot.yMax = 1;
    for (const auto& run : r.sfgmp) {
      io::Series s;
      for (const auto& rec : run.result.trace) {
        s.x.push_back(rec.iteration);
        s.y.push_back(rec.maxOccupancy);
      }
      s.colour = {190, 190, 190};
      plot.series.push_back(std::move(s));
    }
    io::Series mean;
    for (std::size_t i = 0; i < r.sfgmpMeanMaxOccupancy.size(); ++i) {
      mean.x.push_back(static_cast<double>(i));
      mean.y.push_back(r.sfgmpMeanMaxOccupancy[i]);
    }
    mean.colour = {31, 119, 180};
    mean.label = "mean max occupancy";
    plot.series.push_back(std::move(mean));
    if (!r.sfgmpMeanMaxOccupancy.empty()) {
      io::Series half;
      half.x = {0.0, static_cast<double>(r.sfgmpMeanMaxOccupancy.size() - 1)};
      half.y = {0.5, 0.5};
      half.colour = {214, 39, 40};
      half.dashed = true;
      half.label = "P = 0.5";
      plot.series.push_back(std::move(half));
    }
    png(io::renderPlot(plot), "fig4b_convergence.png");
  }
  return written;
}

}  // namespace sfgmp::experiments
