/// \file bench_localization.cpp
/// \brief Localisation on the Intel-Lab log with the Hilbert map (sfgmp::mrpt::CHilbertMap and its
/// sensor model, sfgmp::ScanLikelihoodModel) beside MRPT's COccupancyGridMap2D (5 cm, its
/// default likelihood field), both built from the same training scans (blocks of 10, every
/// 10th held out):
///
///  1. likelihood: on 20 training scans, is the likelihood at the log's pose higher than at the
///     pose shifted by 0.25 m (+-x, +-y) or turned by 5 degrees (+-)? 120 cases per map, and the
///     time per scan likelihood (the median over repeated passes);
///  2. scene: the time to draw each map into a 3D scene (getVisualizationInto), the Hilbert map's
///     first call and its later ones (its texture kept) beside the grid's;
///  3. mcl: MRPT's particle filter (CMonteCarloLocalization2D, standard proposal) over the whole
///     log, the same initial particles (drawn around a start perturbed by 0.5 m and 10 degrees),
///     the same odometry (consecutive log poses with seeded noise) and scans for both maps:
///     position and heading error of the filter's mean over the run, and the time per update.
///
/// Every figure is printed beside the grid's from the same run (table + JSON).
/// usage: bench_localization [--data-dir DIR] [--part likelihood|scene|mcl|all] [--particles N]
///                           [--runs R] [--json FILE]

#include "bench_common.hpp"
#include "sfgmp/dataset.hpp"
#include "sfgmp/hilbert_map.hpp"
#include "sfgmp/io/carmen.hpp"
#include "sfgmp/mrpt/CHilbertMap.h"
#include "sfgmp/mrpt/grid_baseline.hpp"
#include "sfgmp/mrpt/scan_conversion.hpp"
#include "sfgmp/statistics.hpp"

#include <mrpt/bayes/CParticleFilter.h>
#include <mrpt/maps/COccupancyGridMap2D.h>
#include <mrpt/obs/CActionCollection.h>
#include <mrpt/obs/CActionRobotMovement2D.h>
#include <mrpt/obs/CSensoryFrame.h>
#include <mrpt/opengl/CSetOfObjects.h>
#include <mrpt/random/RandomGenerators.h>
#include <mrpt/slam/CMonteCarloLocalization2D.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <random>
#include <string>
#include <vector>

namespace {

using Clock = std::chrono::steady_clock;
using sfgmp::LaserScan;
constexpr double kPi = 3.14159265358979323846;

double seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

using sfgmp::mean;
using sfgmp::median;

// The two maps, built from the same training scans.
struct Maps {
  std::shared_ptr<sfgmp::mrpt::CHilbertMap> hilbert;
  std::shared_ptr<mrpt::maps::COccupancyGridMap2D> grid;
  double hilbertFitSeconds = 0, gridSeconds = 0;
};

Maps buildMaps(const std::vector<LaserScan>& all) {
  Maps m;
  // The Hilbert map exactly as `sfgmp convert --holdout-every 10` + `sfgmp fit` build it.
  sfgmp::LabelledPoints<2> train, test;
  sfgmp::splitByScanBlocks(sfgmp::scansToPoints(all, sfgmp::ScanSamplingOptions{}), 10, 10, train,
                           test);
  auto t0 = Clock::now();
  m.hilbert = std::make_shared<sfgmp::mrpt::CHilbertMap>(
      sfgmp::HilbertMap<2>::fit(train, sfgmp::HilbertMapOptions{}));
  m.hilbertFitSeconds = seconds(t0, Clock::now());
  std::vector<LaserScan> trainScans;
  for (size_t i = 0; i < all.size(); ++i)
    if (!sfgmp::isHeldOut(static_cast<int>(i), 10, 10)) trainScans.push_back(all[i]);
  sfgmp::mrpt::OccupancyGridBaseline grid(train.bounds());  // 5 cm, MRPT's defaults
  grid.insert(trainScans);
  m.gridSeconds = grid.insertionSeconds();
  m.grid = std::make_shared<mrpt::maps::COccupancyGridMap2D>(grid.grid());
  return m;
}

// ---------------------------------------------------------------- 1. likelihood

struct Discrimination {
  int wins = 0, cases = 0;
  double secondsPerScan = 0;
};

Discrimination discriminate(const mrpt::maps::CMetricMap& map,
                            const std::vector<mrpt::obs::CObservation2DRangeScan>& obs,
                            const std::vector<mrpt::poses::CPose2D>& poses, int repeats) {
  const std::vector<mrpt::poses::CPose2D> offsets = {
      {0.25, 0, 0}, {-0.25, 0, 0}, {0, 0.25, 0}, {0, -0.25, 0}, {0, 0, 5 * kPi / 180},
      {0, 0, -5 * kPi / 180}};
  Discrimination d;
  std::vector<double> times;
  for (int rep = 0; rep < repeats; ++rep) {
    int wins = 0, cases = 0, calls = 0;
    const auto t0 = Clock::now();
    for (size_t k = 0; k < obs.size(); ++k) {
      const mrpt::poses::CPose2D& truth = poses[k];
      const double atTruth = map.computeObservationLikelihood(obs[k], mrpt::poses::CPose3D(truth));
      ++calls;
      for (const auto& o : offsets) {
        // Shifts in the world frame, turns about the robot.
        const mrpt::poses::CPose2D off(truth.x() + o.x(), truth.y() + o.y(), truth.phi() + o.phi());
        const double l = map.computeObservationLikelihood(obs[k], mrpt::poses::CPose3D(off));
        ++calls;
        ++cases;
        if (atTruth > l) ++wins;
      }
    }
    times.push_back(seconds(t0, Clock::now()) / calls);
    d.wins = wins;
    d.cases = cases;
  }
  d.secondsPerScan = median(times);
  return d;
}

nlohmann::json likelihoodPart(const Maps& maps, const std::vector<LaserScan>& all) {
  // 20 training scans spread over the log.
  std::vector<size_t> trainIndex;
  for (size_t i = 0; i < all.size(); ++i)
    if (!sfgmp::isHeldOut(static_cast<int>(i), 10, 10)) trainIndex.push_back(i);
  std::vector<mrpt::obs::CObservation2DRangeScan> obs;
  std::vector<mrpt::poses::CPose2D> poses;
  for (int k = 0; k < 20; ++k) {
    const size_t i = trainIndex[(trainIndex.size() * static_cast<size_t>(k)) / 20 + 5];
    mrpt::obs::CObservation2DRangeScan o;
    mrpt::poses::CPose2D pose;
    sfgmp::mrpt::toMrptScan(all[i], o, pose);
    obs.push_back(o);
    poses.push_back(pose);
  }
  const int repeats = 5;
  const Discrimination h = discriminate(*maps.hilbert, obs, poses, repeats);
  const Discrimination g = discriminate(*maps.grid, obs, poses, repeats);
  std::printf("\n## Scan likelihood: log pose against +-0.25 m / +-5 deg (20 training scans)\n\n"
              "| map | true pose wins | per scan likelihood (us) |\n|---|---|---|\n"
              "| CHilbertMap (ScanLikelihoodModel) | %d / %d (%.1f %%) | %.1f |\n"
              "| COccupancyGridMap2D 5 cm (likelihood field) | %d / %d (%.1f %%) | %.1f |\n",
              h.wins, h.cases, 100.0 * h.wins / h.cases, 1e6 * h.secondsPerScan, g.wins, g.cases,
              100.0 * g.wins / g.cases, 1e6 * g.secondsPerScan);
  std::printf("time ratio (Hilbert / grid): %.2f\n", h.secondsPerScan / g.secondsPerScan);
  return {{"hilbert", {{"wins", h.wins}, {"cases", h.cases}, {"us_per_scan", 1e6 * h.secondsPerScan}}},
          {"grid", {{"wins", g.wins}, {"cases", g.cases}, {"us_per_scan", 1e6 * g.secondsPerScan}}},
          {"time_ratio", h.secondsPerScan / g.secondsPerScan}};
}

// ---------------------------------------------------------------- 3D scene

// Time per getVisualizationInto (what a 3D view does every step): the Hilbert map's first call
// (its texture computed), then cached calls, beside the grid's.
nlohmann::json scenePart(const Maps& maps, int repeats) {
  const auto draw = [](const mrpt::maps::CMetricMap& m) {
    mrpt::opengl::CSetOfObjects scene;
    const auto t0 = Clock::now();
    m.getVisualizationInto(scene);
    return seconds(t0, Clock::now());
  };
  // A copy starts without a texture.
  const sfgmp::mrpt::CHilbertMap fresh(*maps.hilbert);
  const double first = draw(fresh);
  std::vector<double> h, g;
  for (int r = 0; r < repeats; ++r) {  // interleaved, so the machine's load hits both alike
    h.push_back(draw(fresh));
    g.push_back(draw(*maps.grid));
  }
  std::printf("\n## 3D scene (getVisualizationInto), median of %d calls\n\n"
              "| map | ms per call |\n|---|---|\n"
              "| CHilbertMap, first call (texture computed) | %.1f |\n"
              "| CHilbertMap, later calls (texture cached) | %.2f |\n"
              "| COccupancyGridMap2D 5 cm | %.2f |\n",
              repeats, 1e3 * first, 1e3 * median(h), 1e3 * median(g));
  return {{"hilbert_first_ms", 1e3 * first},
          {"hilbert_cached_ms", 1e3 * median(h)},
          {"grid_ms", 1e3 * median(g)}};
}

// ---------------------------------------------------------------- 2. MCL

struct McRun {
  std::vector<double> position, heading, updateSeconds;
};

struct McSetup {
  std::vector<mrpt::obs::CActionCollection> actions;
  std::vector<mrpt::obs::CSensoryFrame> frames;
  std::vector<mrpt::poses::CPose2D> truth;
  std::vector<mrpt::math::TPose2D> initialParticles;
};

// Odometry = consecutive log poses composed with seeded noise (5 cm + 5 % of the distance,
// 1 deg + 5 % of the turn); the filter's motion model is MRPT's Gaussian one, wide enough for it.
McSetup mclSetup(const std::vector<LaserScan>& all, int particles, std::uint64_t seed) {
  McSetup s;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  mrpt::obs::CActionRobotMovement2D::TMotionModelOptions motion;
  motion.modelSelection = mrpt::obs::CActionRobotMovement2D::mmGaussian;
  motion.gaussianModel.a1 = 0.1;
  motion.gaussianModel.a2 = 0.05;  // m / rad
  motion.gaussianModel.a3 = 0.1;   // rad / m
  motion.gaussianModel.a4 = 0.1;
  motion.gaussianModel.minStdXY = 0.06;
  motion.gaussianModel.minStdPHI = 1.5 * kPi / 180;
  mrpt::poses::CPose2D previous;
  for (size_t i = 0; i < all.size(); ++i) {
    mrpt::obs::CObservation2DRangeScan::Ptr obs = mrpt::obs::CObservation2DRangeScan::Create();
    mrpt::poses::CPose2D pose;
    sfgmp::mrpt::toMrptScan(all[i], *obs, pose);
    mrpt::poses::CPose2D increment = i == 0 ? mrpt::poses::CPose2D() : pose - previous;
    if (i > 0) {
      const double dist = std::hypot(increment.x(), increment.y());
      const double turn = std::abs(increment.phi());
      const double sxy = 0.05 + 0.05 * dist, sphi = kPi / 180 + 0.05 * turn;
      increment = increment + mrpt::poses::CPose2D(sxy * gauss(rng), sxy * gauss(rng),
                                                   sphi * gauss(rng));
    }
    mrpt::obs::CActionRobotMovement2D move;
    move.computeFromOdometry(increment, motion);
    mrpt::obs::CActionCollection acts;
    acts.insert(move);
    mrpt::obs::CSensoryFrame frame;
    frame.insert(obs);
    s.actions.push_back(acts);
    s.frames.push_back(frame);
    s.truth.push_back(pose);
    previous = pose;
  }
  // The start: the first pose perturbed by 0.5 m in a random direction and 10 degrees; the
  // particles spread around it by the same amounts.
  const double dir = 2 * kPi * std::uniform_real_distribution<double>(0, 1)(rng);
  const mrpt::poses::CPose2D& t0 = s.truth.front();
  const mrpt::math::TPose2D start(t0.x() + 0.5 * std::cos(dir), t0.y() + 0.5 * std::sin(dir),
                                  t0.phi() + 10 * kPi / 180);
  for (int k = 0; k < particles; ++k)
    s.initialParticles.emplace_back(start.x + 0.5 * gauss(rng), start.y + 0.5 * gauss(rng),
                                    start.phi + (10 * kPi / 180) * gauss(rng));
  return s;
}

// One filter on one map.
struct Filter {
  Filter(const mrpt::maps::CMetricMap::Ptr& map, const McSetup& s)
      : pdf(s.initialParticles.size()) {
    for (size_t k = 0; k < s.initialParticles.size(); ++k) {
      pdf.m_particles[k].d = s.initialParticles[k];
      pdf.m_particles[k].log_w = 0;
    }
    pdf.options.metricMap = map;
    pf.m_options.PF_algorithm = mrpt::bayes::CParticleFilter::pfStandardProposal;
    pf.m_options.resamplingMethod = mrpt::bayes::CParticleFilter::prSystematic;
    pf.m_options.adaptiveSampleSize = false;
    pf.m_options.BETA = 0.5;
    pf.setVerbosityLevel(mrpt::system::LVL_ERROR);
  }
  mrpt::slam::CMonteCarloLocalization2D pdf;
  mrpt::bayes::CParticleFilter pf;
  McRun run;
};

// Both filters advance in lockstep, step by step, so that the machine's load (shared, noisy)
// weighs on both alike; each draws from its own copy of MRPT's random generator, seeded alike.
void runMcl(const McSetup& s, std::uint64_t seed, Filter& a, Filter& b) {
  auto& global = mrpt::random::getRandomGenerator();
  global.randomize(static_cast<uint32_t>(seed));
  mrpt::random::CRandomGenerator streamA = global, streamB = global;
  for (size_t i = 0; i < s.frames.size(); ++i) {
    for (auto [f, stream] : {std::pair<Filter*, mrpt::random::CRandomGenerator*>{&a, &streamA},
                             {&b, &streamB}}) {
      global = *stream;
      const auto t0 = Clock::now();
      f->pf.executeOn(f->pdf, &s.actions[i], &s.frames[i]);
      f->run.updateSeconds.push_back(seconds(t0, Clock::now()));
      *stream = global;
      const mrpt::poses::CPose2D est = f->pdf.getMeanVal();
      f->run.position.push_back(std::hypot(est.x() - s.truth[i].x(), est.y() - s.truth[i].y()));
      f->run.heading.push_back(std::abs(std::remainder(est.phi() - s.truth[i].phi(), 2 * kPi)));
    }
  }
}

nlohmann::json summarise(const McRun& r) {
  const size_t n = r.position.size();
  const std::vector<double> secondHalf(r.position.begin() + static_cast<long>(n / 2),
                                       r.position.end());
  long within = 0;
  for (double e : r.position) within += e <= 0.3;
  return {{"mean_position_error_m", mean(r.position)},
          {"mean_heading_error_deg", mean(r.heading) * 180 / kPi},
          {"median_position_error_m", median(r.position)},
          {"mean_position_error_second_half_m", mean(secondHalf)},
          {"final_position_error_m", r.position.back()},
          {"within_0_3_m", within},
          {"steps", n},
          {"ms_per_update_median", 1e3 * median(r.updateSeconds)},
          {"ms_per_update_mean", 1e3 * mean(r.updateSeconds)}};
}

nlohmann::json mclPart(const Maps& maps, const std::vector<LaserScan>& all, int particles,
                       int runs) {
  nlohmann::json out = nlohmann::json::array();
  std::printf("\n## MCL (CMonteCarloLocalization2D, %d particles, start off by 0.5 m / 10 deg)\n\n"
              "| run | map | mean pos. error (m) | mean heading error (deg) | 2nd half pos. (m) | "
              "within 0.3 m | ms / update (median) |\n|---|---|---|---|---|---|---|\n",
              particles);
  std::vector<double> hErr, gErr, hTime, gTime, hHead, gHead;
  for (int r = 0; r < runs; ++r) {
    const std::uint64_t seed = 1000 + static_cast<std::uint64_t>(r);
    const McSetup s = mclSetup(all, particles, seed);
    Filter h(maps.hilbert, s), g(maps.grid, s);
    runMcl(s, seed, h, g);
    const nlohmann::json hj = summarise(h.run), gj = summarise(g.run);
    for (const auto& [name, j] : {std::pair<const char*, const nlohmann::json&>{"CHilbertMap", hj},
                                  {"COccupancyGridMap2D", gj}})
      std::printf("| %d | %s | %.3f | %.2f | %.3f | %ld / %zu | %.2f |\n", r, name,
                  j["mean_position_error_m"].get<double>(),
                  j["mean_heading_error_deg"].get<double>(),
                  j["mean_position_error_second_half_m"].get<double>(),
                  j["within_0_3_m"].get<long>(), j["steps"].get<size_t>(),
                  j["ms_per_update_median"].get<double>());
    out.push_back({{"seed", seed}, {"hilbert", hj}, {"grid", gj}});
    hErr.push_back(hj["mean_position_error_m"]);
    gErr.push_back(gj["mean_position_error_m"]);
    hHead.push_back(hj["mean_heading_error_deg"]);
    gHead.push_back(gj["mean_heading_error_deg"]);
    hTime.push_back(hj["ms_per_update_median"]);
    gTime.push_back(gj["ms_per_update_median"]);
  }
  std::printf("\nover %d runs (median of the runs): mean position error %.3f m (grid %.3f m), "
              "mean heading error %.2f deg (grid %.2f deg), %.2f ms per update (grid %.2f ms, "
              "ratio %.2f)\n",
              runs, median(hErr), median(gErr), median(hHead), median(gHead), median(hTime),
              median(gTime), median(hTime) / median(gTime));
  return {{"particles", particles},
          {"runs", out},
          {"median_mean_position_error_m", {{"hilbert", median(hErr)}, {"grid", median(gErr)}}},
          {"median_mean_heading_error_deg", {{"hilbert", median(hHead)}, {"grid", median(gHead)}}},
          {"median_ms_per_update", {{"hilbert", median(hTime)}, {"grid", median(gTime)}}},
          {"time_ratio", median(hTime) / median(gTime)}};
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("Localisation on the Intel-Lab log: CHilbertMap beside COccupancyGridMap2D "
               "(scan likelihood; 3D scene; MRPT's particle filter)",
               "bench_localization");
  std::string dataDir, part = "all", jsonPath;
  int particles = 500, runs = 3;
  sfgmp::bench::addDataDir(app, dataDir);
  app.add_option("--part", part, "likelihood, scene, mcl or all")
      ->check(CLI::IsMember({"likelihood", "mcl", "scene", "all"}));
  app.add_option("--particles", particles, "Particles of the filter")->check(CLI::PositiveNumber);
  app.add_option("--runs", runs, "MCL runs (seeds 1000, 1001, ...)")->check(CLI::PositiveNumber);
  app.add_option("--json", jsonPath, "Also write the JSON here");
  return sfgmp::bench::run(app, argc, argv, [&] {
    const auto log = sfgmp::io::readCarmenLog(dataDir + "/intel/intel.gfs.log");
    const Maps maps = buildMaps(log.scans);
    nlohmann::json j;
    j["maps"] = {{"hilbert_fit_seconds", maps.hilbertFitSeconds},
                 {"grid_insert_seconds", maps.gridSeconds},
                 {"hilbert_likelihood_decimation",
                  maps.hilbert->likelihoodOptions.decimation},
                 {"grid_likelihood_decimation", maps.grid->likelihoodOptions.LF_decimation}};
    std::printf("maps from %zu training scans of %zu: Hilbert fit %.2f s, grid insertion %.2f s\n",
                log.scans.size() - log.scans.size() / 10, log.scans.size(),
                maps.hilbertFitSeconds, maps.gridSeconds);
    if (part == "likelihood" || part == "all") j["likelihood"] = likelihoodPart(maps, log.scans);
    if (part == "scene" || part == "all") j["scene"] = scenePart(maps, 20);
    if (part == "mcl" || part == "all") j["mcl"] = mclPart(maps, log.scans, particles, runs);
    sfgmp::bench::writeJson(jsonPath, j);
    std::cout << "\n" << j.dump() << "\n";
  });
}
