/// \file simulation_report.cpp
/// \brief The simulation study's report: JSON (with what the figures draw), the markdown table
/// and the raster map images (see simulation.hpp; the figures are sfgmp.plot's).

#include "sfgmp/experiments/simulation.hpp"

#include "sfgmp/io/render.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace sfgmp::experiments {
namespace {

constexpr double kImagePixel = 0.02;  // m per pixel of the map images

// A polyline as [[x, y], ...].
nlohmann::json pointsJson(const PointSet<2>& points) {
  nlohmann::json out = nlohmann::json::array();
  for (Eigen::Index i = 0; i < points.rows(); ++i) out.push_back({points(i, 0), points(i, 1)});
  return out;
}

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
  // What the figures draw: the path and the max occupancy after each iteration.
  j["path"] = pointsJson(hasPath(r.result.status) ? r.result.path : PointSet<2>(0, 2));
  nlohmann::json iterations = nlohmann::json::array(), occupancy = nlohmann::json::array();
  for (const auto& rec : r.result.trace) {
    iterations.push_back(rec.iteration);
    occupancy.push_back(rec.maxOccupancy);
  }
  j["trace"] = {{"iteration", iterations}, {"max_occupancy", occupancy}};
  return j;
}

std::string fixed(double v, int digits = 3) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

}  // namespace

std::string simulationJson(const SimulationReport& r) {
  const SimulationOptions& o = r.options;
  nlohmann::json j;
  j["world"] = {{"seed", o.world.seed},
                {"obstacles", r.world.obstacles()},
                {"start", {r.world.start[0], r.world.start[1]}},
                {"goal", {r.world.goal[0], r.world.goal[1]}},
                {"bounds", {r.world.bounds.lo[0], r.world.bounds.lo[1], r.world.bounds.hi[0],
                            r.world.bounds.hi[1]}}};
  j["world"]["discs"] = nlohmann::json::array();
  for (const auto& d : r.world.discs)
    j["world"]["discs"].push_back({d.centre[0], d.centre[1], d.radius});
  j["world"]["boxes"] = nlohmann::json::array();
  for (const auto& b : r.world.boxes)
    j["world"]["boxes"].push_back({b.centre[0], b.centre[1], b.halfSize[0], b.halfSize[1]});
  j["map"] = {{"training_points", r.data.size()},
              {"fit_seconds", r.fitSeconds},
              {"agreement", r.mapAgreement}};
  j["rkhs_cost_field"] = runJson(r.rkhsCost);
  j["rkhs_cost_field"]["iterates"] = nlohmann::json::array();
  for (const auto& p : r.rkhsCostSnapshots)
    j["rkhs_cost_field"]["iterates"].push_back(pointsJson(p));
  j["rkhs_hilbert_map"] = nlohmann::json::array();
  for (const auto& run : r.rkhsMap) j["rkhs_hilbert_map"].push_back(runJson(run));
  j["sfgmp"] = nlohmann::json::array();
  for (const auto& run : r.sfgmp) j["sfgmp"].push_back(runJson(run));
  j["sfgmp_successes"] = r.sfgmpSuccesses;
  j["sfgmp_seeds"] = static_cast<int>(r.sfgmp.size());
  j["sfgmp_mean_path"] = metricsJson(r.sfgmpMeanPathMetrics);
  j["sfgmp_mean_path"]["path"] = pointsJson(r.sfgmpMeanPath);
  j["sfgmp_mean_max_occupancy"] = r.sfgmpMeanMaxOccupancy;
  j["rkhs_hilbert_map_successes"] = r.rkhsMapSuccesses;
  nlohmann::json train = nlohmann::json::array();
  for (Eigen::Index i = 0; i < r.data.size(); ++i)
    train.push_back({r.data.points(i, 0), r.data.points(i, 1), r.data.labels[i]});
  j["training_data"] = train;  // [x, y, label]
  j["images"] = {{"hilbert_map", "hilbert_map.png"},
                 {"cost_field", "cost_field.png"},
                 {"pixel_size", kImagePixel}};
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

std::vector<std::string> writeSimulationImages(const SimulationReport& r,
                                               const std::string& dir) {
  io::RenderOptions ro;
  ro.pixelSize = kImagePixel;
  const DistanceCostField<2> cost(r.world, r.options.cost);
  const std::string map = dir + "/hilbert_map.png", field = dir + "/cost_field.png";
  io::writePng(io::renderOccupancy(*r.map, r.world.bounds, ro).image, map);
  io::writePng(io::renderOccupancy(cost, r.world.bounds, ro).image, field);
  return {map, field};
}

}  // namespace sfgmp::experiments
