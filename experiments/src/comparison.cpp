/// \file comparison.cpp
/// \brief SFGMP vs the OMPL baselines over start-goal pairs (see comparison.hpp).

#include "sfgmp/experiments/comparison.hpp"

#include "sfgmp/io/atomic_file.hpp"
#include "sfgmp/io/render.hpp"
#include "sfgmp/random.hpp"
#include "sfgmp/statistics.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>

namespace sfgmp::experiments {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string pointJsonText(const double* v, int d) {
  std::ostringstream os;
  os << "(";
  for (int i = 0; i < d; ++i) os << (i ? ", " : "") << v[i];
  os << ")";
  return os.str();
}

std::string displayName(const std::string& planner) {
  return experiments::displayName(plannerFromName(planner));
}

template <int D>
void recordPath(RunRecord<D>& run, const PlannerResult<D>& result, const OccupancyField<D>& field,
                const StartGoal<D>& pair, const PathMetricsOptions& metrics) {
  run.status = result.status;
  run.iterations = result.iterations;
  run.path = result.path;
  if (run.path.rows() >= 2) {
    run.metrics = evaluatePath<D>(field, run.path, pair.start, pair.goal, metrics);
    run.complete = run.metrics.startError <= metrics.endpointTolerance &&
                   run.metrics.goalError <= metrics.endpointTolerance;
  }
  run.maxOccupancyTrace.clear();
  for (const auto& it : result.trace) run.maxOccupancyTrace.push_back(it.maxOccupancy);
}

nlohmann::json statsJson(const PlannerStats& s) {
  const auto num = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nullptr; };
  return {{"success_rate", num(s.successRate)},
          {"max_occupancy_mean", num(s.maxOccupancyMean)},
          {"max_occupancy_std", num(s.maxOccupancyStd)},
          {"length_mean", num(s.lengthMean)},
          {"length_std", num(s.lengthStd)},
          {"time_mean", num(s.timeMean)},
          {"start_length_mean", num(s.startLengthMean)},
          {"start_max_occupancy_mean", num(s.startMaxOccupancyMean)}};
}

std::string fmt(const char* format, double v) {
  if (!std::isfinite(v)) return "—";
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

std::string meanStd(double mean, double stdev, const char* format) {
  if (!std::isfinite(mean)) return "—";
  return fmt(format, mean) + " ± " + fmt(format, stdev);
}

}  // namespace

template <int D>
void ComparisonOptions<D>::validate() const {
  if (planners.empty()) throw InvalidArgument("ComparisonOptions::planners is empty");
  std::set<std::string> seen;
  for (const auto& p : planners) {
    plannerFromName(p);  // throws for an unknown name
    if (!seen.insert(p).second) throw InvalidArgument("planner '" + p + "' listed twice");
  }
  // The table's ranges (nested ones included), then what the nested structs check across
  // their fields.
  ComparisonOptions<D> table = *this;
  table.ompl.timeBudget = budget;  // replaced per run: the budget is what runs
  validateFields(table);
  coarse.validate();
  sfgmp.validate();
  rkhs.validate();
  ::sfgmp::ompl::OmplOptions<D> o = ompl;
  o.timeBudget = budget;
  o.validate();
}

template <int D>
PlannerStats summarize(const std::vector<const RunRecord<D>*>& runs) {
  PlannerStats s;
  s.runs = static_cast<int>(runs.size());
  std::vector<double> occ, len, time, startLen, startOcc;
  int successes = 0;
  for (const RunRecord<D>* r : runs) {
    time.push_back(r->seconds);
    if (r->metrics.success && r->complete) ++successes;
    if (r->complete) {
      occ.push_back(r->metrics.maxOccupancy);
      len.push_back(r->metrics.length);
      if (std::isfinite(r->startLength)) {
        startLen.push_back(r->startLength);
        startOcc.push_back(r->startMaxOccupancy);
      }
    }
  }
  s.completeRuns = static_cast<int>(occ.size());
  s.successRate = runs.empty() ? kNaN : static_cast<double>(successes) / s.runs;
  s.maxOccupancyMean = mean(occ);
  s.maxOccupancyStd = sampleStd(occ);
  s.lengthMean = mean(len);
  s.lengthStd = sampleStd(len);
  s.timeMean = mean(time);
  s.timeMedian = median(time);
  if (!startLen.empty()) {
    s.startLengthMean = mean(startLen);
    s.startMaxOccupancyMean = mean(startOcc);
  }
  return s;
}

template <int D>
Comparison<D> runComparison(const OccupancyField<D>& field,
                            const std::vector<StartGoal<D>>& pairs,
                            const ComparisonOptions<D>& options,
                            const ComparisonProgress& progress) {
  options.validate();
  if (pairs.empty()) throw InvalidArgument("runComparison: no start-goal pairs");
  const Box<D> bounds = field.bounds();
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    for (int half = 0; half < 2; ++half) {
      const Vec<D>& x = half == 0 ? pairs[i].start : pairs[i].goal;
      const char* what = half == 0 ? "start" : "goal";
      if (!x.allFinite() || !bounds.contains(x))
        throw InvalidArgument("pair " + std::to_string(i) + ": " + what + " " +
                              pointJsonText(x.data(), D) +
                              " is not finite or outside the map's bounds " +
                              pointJsonText(bounds.lo.data(), D) + " .. " +
                              pointJsonText(bounds.hi.data(), D));
    }
  }

  Comparison<D> out;
  out.planners = options.planners;
  out.repetitions = options.repetitions;
  out.budget = options.budget;
  out.pairs.resize(pairs.size());
  const double total = static_cast<double>(pairs.size()) * options.repetitions *
                       static_cast<double>(options.planners.size());
  double done = 0;

  for (std::size_t i = 0; i < pairs.size(); ++i) {
    PairResult<D>& pr = out.pairs[i];
    pr.pair = pairs[i];
    const StartGoal<D>& q = pairs[i];
    // Repetitions outermost, so slow drifts of the machine's load hit every planner alike.
    for (int r = 0; r < options.repetitions; ++r) {
      const std::uint64_t seed =
          mixSeed(options.seed + 7919ULL * static_cast<std::uint64_t>(i) +
                  static_cast<std::uint64_t>(r));
      for (const std::string& name : options.planners) {
        RunRecord<D> run;
        run.seed = seed;
        // Every planner gets this repetition's seed (OMPL's reduced to its range).
        PlannerOptions<D> po;
        po.sfgmp = options.sfgmp;
        po.sfgmp.seed = seed;
        po.rkhs = options.rkhs;
        po.coarse = options.coarse;
        po.coarse.seed = ompl::omplSeed(seed);
        po.ompl = options.ompl;
        po.ompl.timeBudget = options.budget;
        po.ompl.seed = ompl::omplSeed(seed);
        const PlanOutcome<D> outcome = plan<D>(plannerFromName(name), field, q.start, q.goal, po);
        if (const auto& sf = outcome.sfgmp) {
          run.initUsed = sf->init.used;
          run.initSeconds = sf->init.seconds;
          run.buildSeconds = sf->init.buildSeconds;
          if (sf->init.chosen >= 0) {
            run.startLength = sf->init.startLength;
            run.startMaxOccupancy = sf->init.startMaxOccupancy;
          }
        }
        recordPath<D>(run, outcome.result, field, q, options.metrics);
        run.seconds = outcome.result.planSeconds;
        pr.runs[name].push_back(std::move(run));
        done += 1;
        if (progress) {
          std::ostringstream msg;
          msg << "pair " << i + 1 << "/" << pairs.size() << " rep " << r + 1 << "/"
              << options.repetitions << " " << name;
          progress(done / total, msg.str());
        }
      }
    }
    for (const std::string& name : options.planners) {
      std::vector<const RunRecord<D>*> runs;
      for (const auto& run : pr.runs[name]) runs.push_back(&run);
      pr.stats[name] = summarize<D>(runs);
    }
  }
  for (const std::string& name : options.planners) {
    std::vector<const RunRecord<D>*> runs;
    for (const auto& pr : out.pairs)
      for (const auto& run : pr.runs.at(name)) runs.push_back(&run);
    out.summary[name] = summarize<D>(runs);
  }
  return out;
}

template <int D>
std::string comparisonJson(const Comparison<D>& comparison) {
  nlohmann::json pairs = nlohmann::json::array();
  for (const auto& pr : comparison.pairs) {
    nlohmann::json results = nlohmann::json::object();
    for (const auto& name : comparison.planners) results[name] = statsJson(pr.stats.at(name));
    std::vector<double> s(pr.pair.start.data(), pr.pair.start.data() + D);
    std::vector<double> g(pr.pair.goal.data(), pr.pair.goal.data() + D);
    pairs.push_back({{"start", s}, {"goal", g}, {"results", results}});
  }
  nlohmann::json summary = nlohmann::json::object();
  for (const auto& name : comparison.planners)
    summary[name] = statsJson(comparison.summary.at(name));
  return nlohmann::json{{"pairs", pairs}, {"summary", summary}}.dump();
}

template <int D>
std::optional<SfgmpVersusBaselines> sfgmpVersusBaselines(const Comparison<D>& comparison,
                                                         double lengthFactor) {
  const auto& ps = comparison.planners;
  for (const char* n : {"sfgmp", "rrtstar", "prmstar"})
    if (std::find(ps.begin(), ps.end(), n) == ps.end()) return std::nullopt;
  SfgmpVersusBaselines v;
  v.lengthFactor = lengthFactor;
  v.budget = comparison.budget;
  std::vector<double> times;
  double init = 0;
  for (std::size_t k = 0; k < comparison.pairs.size(); ++k) {
    const auto& pr = comparison.pairs[k];
    const PlannerStats& sf = pr.stats.at("sfgmp");
    const PlannerStats& rrt = pr.stats.at("rrtstar");
    const PlannerStats& prm = pr.stats.at("prmstar");
    if (sf.successRate < 1.0) v.sfgmpMissingPairs.push_back(k);
    const auto atMost = [](double a, double b) { return !std::isfinite(b) || a <= b; };
    const bool occupancy = std::isfinite(sf.maxOccupancyMean) &&
                           atMost(sf.maxOccupancyMean, rrt.maxOccupancyMean) &&
                           atMost(sf.maxOccupancyMean, prm.maxOccupancyMean);
    const bool length =
        std::isfinite(sf.lengthMean) && atMost(sf.lengthMean, lengthFactor * rrt.lengthMean);
    if (!(occupancy && length)) v.dominanceMissingPairs.push_back(k);
    for (const auto& run : pr.runs.at("sfgmp")) {
      times.push_back(run.seconds);
      init += run.initSeconds;
      v.sfgmpBuildSeconds += run.buildSeconds;
    }
  }
  if (!comparison.pairs.empty())
    v.dominatedFraction = 1.0 - static_cast<double>(v.dominanceMissingPairs.size()) /
                                    static_cast<double>(comparison.pairs.size());
  if (!times.empty()) {
    v.sfgmpMeanInitSeconds = init / static_cast<double>(times.size());
    v.sfgmpMedianSeconds = median(times);
  }
  return v;
}

template <int D>
std::string comparisonTable(const Comparison<D>& comparison) {
  std::ostringstream os;
  os << "Performance comparison (the paper's Table I): " << comparison.pairs.size()
     << " start-goal pair(s) x " << comparison.repetitions
     << " repetition(s); OMPL planners' budget " << fmt("%g", comparison.budget)
     << " s. Mean ± sample std over runs with a complete path; success = max occupancy < 0.5"
        " with both ends at start and goal; time per run (SFGMP: its initial path included, the "
        "global stage's one-off lattice build excluded).\n\n";
  os << "| |";
  for (const auto& n : comparison.planners) os << " " << displayName(n) << " |";
  os << "\n| --- |";
  for (std::size_t i = 0; i < comparison.planners.size(); ++i) os << " ---: |";
  os << "\n";
  const auto row = [&](const char* label, auto cell) {
    os << "| " << label << " |";
    for (const auto& n : comparison.planners) os << " " << cell(comparison.summary.at(n)) << " |";
    os << "\n";
  };
  row("Maximum occupancy",
      [](const PlannerStats& s) { return meanStd(s.maxOccupancyMean, s.maxOccupancyStd, "%.2f"); });
  row("Path length [m]",
      [](const PlannerStats& s) { return meanStd(s.lengthMean, s.lengthStd, "%.2f"); });
  row("Success rate", [](const PlannerStats& s) { return fmt("%.0f %%", 100 * s.successRate); });
  row("Planning time, mean [s]", [](const PlannerStats& s) { return fmt("%.3f", s.timeMean); });
  row("Planning time, median [s]",
      [](const PlannerStats& s) { return fmt("%.3f", s.timeMedian); });
  row("Starting path: maximum occupancy",
      [](const PlannerStats& s) { return fmt("%.2f", s.startMaxOccupancyMean); });
  row("Starting path: length [m]",
      [](const PlannerStats& s) { return fmt("%.2f", s.startLengthMean); });
  os << "\nThe paper's Table I (one pair of about 21 m on its Intel-Lab map), for scale: SFGMP "
        "0.36 ± 0.02 / 20.90 ± 0.10 m, RRT* 0.44 ± 0.03 / 21.50 ± 0.10 m, PRM* 0.46 ± 0.03 / "
        "22.50 ± 0.50 m (maximum occupancy / length).\n";

  if (const auto v = sfgmpVersusBaselines(comparison)) {
    const auto list = [](const std::vector<std::size_t>& ids) {
      std::string out;
      for (std::size_t i : ids) out += (out.empty() ? "" : ", ") + std::to_string(i);
      return out.empty() ? std::string("none") : out;
    };
    const std::size_t n = comparison.pairs.size();
    os << "\nSFGMP against RRT* and PRM*, pair by pair:\n\n"
       << "- " << (v->everyPair() ? "PASS" : "FAIL") << " SFGMP succeeds in every run on every "
       << "pair: " << n - v->sfgmpMissingPairs.size() << "/" << n << " pairs (missing: "
       << list(v->sfgmpMissingPairs) << ")\n"
       << "- " << (v->dominates() ? "PASS" : "FAIL") << " on every pair SFGMP's mean max "
       << "occupancy <= RRT*'s and PRM*'s and its mean length <= " << fmt("%.2f", v->lengthFactor)
       << " x RRT*'s: " << fmt("%.0f %%", 100 * v->dominatedFraction) << " (missing: "
       << list(v->dominanceMissingPairs) << ")\n"
       << "- " << (v->fast() ? "PASS" : "FAIL") << " SFGMP's median time, initial path "
       << "included, <= 0.030 s: " << fmt("%.4f", v->sfgmpMedianSeconds)
       << " s (initial path " << fmt("%.4f", v->sfgmpMeanInitSeconds)
       << " s on average; the lattice build, once per map, " << fmt("%.3f", v->sfgmpBuildSeconds)
       << " s apart)\n";
  }

  os << "\n| pair | start | goal | planner | success | max occupancy | length [m] | time [s] |\n"
     << "| ---: | --- | --- | --- | ---: | ---: | ---: | ---: |\n";
  for (std::size_t i = 0; i < comparison.pairs.size(); ++i) {
    const auto& pr = comparison.pairs[i];
    for (const auto& n : comparison.planners) {
      const PlannerStats& s = pr.stats.at(n);
      os << "| " << i << " | " << pointJsonText(pr.pair.start.data(), D) << " | "
         << pointJsonText(pr.pair.goal.data(), D) << " | " << displayName(n) << " | "
         << fmt("%.0f %%", 100 * s.successRate) << " | "
         << meanStd(s.maxOccupancyMean, s.maxOccupancyStd, "%.3f") << " | "
         << meanStd(s.lengthMean, s.lengthStd, "%.2f") << " | " << fmt("%.3f", s.timeMean)
         << " |\n";
    }
  }
  return os.str();
}

std::vector<std::string> writeComparisonFigureData(const Comparison<2>& comparison,
                                                   const OccupancyField<2>& field,
                                                   const std::string& dir,
                                                   const FigureOptions& options) {
  options.validate();
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw std::runtime_error("cannot create the folder " + dir + ": " + ec.message());

  const auto points = [](const PointSet<2>& path) {
    nlohmann::json out = nlohmann::json::array();
    for (Eigen::Index i = 0; i < path.rows(); ++i) out.push_back({path(i, 0), path(i, 1)});
    return out;
  };
  const auto num = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nullptr; };
  const Box<2> bounds = field.bounds();
  nlohmann::json j = {{"image", "map.png"},
                      {"bounds", {bounds.lo[0], bounds.lo[1], bounds.hi[0], bounds.hi[1]}},
                      {"pixel_size", options.pixelSize},
                      {"planners", comparison.planners},
                      {"overlay_runs", options.overlayRuns}};
  j["display_names"] = nlohmann::json::object();
  for (const auto& name : comparison.planners) j["display_names"][name] = displayName(name);
  j["pairs"] = nlohmann::json::array();
  const std::size_t nPairs = options.allPairs ? comparison.pairs.size()
                                              : std::min<std::size_t>(1, comparison.pairs.size());
  for (std::size_t i = 0; i < nPairs; ++i) {
    const auto& pr = comparison.pairs[i];
    nlohmann::json pair = {{"index", i},
                           {"start", {pr.pair.start[0], pr.pair.start[1]}},
                           {"goal", {pr.pair.goal[0], pr.pair.goal[1]}}};
    for (const auto& name : comparison.planners) {
      nlohmann::json paths = nlohmann::json::array(), traces = nlohmann::json::array();
      for (const auto& run : pr.runs.at(name)) {
        if (run.path.rows() >= 2 && static_cast<int>(paths.size()) < options.overlayRuns)
          paths.push_back(points(run.path));
        traces.push_back(run.maxOccupancyTrace);
      }
      const PlannerStats& st = pr.stats.at(name);
      pair["planners"][name] = {{"paths", paths},
                                {"max_occupancy_traces", traces},
                                {"runs", st.runs},
                                {"max_occupancy_mean", num(st.maxOccupancyMean)},
                                {"max_occupancy_std", num(st.maxOccupancyStd)},
                                {"length_mean", num(st.lengthMean)},
                                {"length_std", num(st.lengthStd)}};
    }
    j["pairs"].push_back(pair);
  }
  io::RenderOptions ro;
  ro.pixelSize = options.pixelSize;
  const std::filesystem::path folder(dir);
  const std::string image = (folder / "map.png").string(), data = (folder / "figures.json").string();
  io::writePng(io::renderOccupancy(field, bounds, ro).image, image);
  if (const auto* slice = dynamic_cast<const io::HorizontalSlice*>(&field)) j["slice_z"] = slice->z();
  io::writeFileAtomic(data, j.dump() + "\n");
  return {image, data};
}

std::vector<std::string> writeComparisonFigureData(const Comparison<3>& comparison,
                                                   const OccupancyField<3>& field,
                                                   const std::string& dir,
                                                   const FigureOptions& options) {
  const double z = comparison.pairs.empty()
                       ? 0.5 * (field.bounds().lo[2] + field.bounds().hi[2])
                       : comparison.pairs.front().pair.start[2];
  // The projection onto x, y of everything the 2D figure data holds.
  Comparison<2> flat;
  flat.planners = comparison.planners;
  flat.summary = comparison.summary;
  flat.repetitions = comparison.repetitions;
  flat.budget = comparison.budget;
  for (const auto& pr : comparison.pairs) {
    PairResult<2> p;
    p.pair.start = pr.pair.start.head<2>();
    p.pair.goal = pr.pair.goal.head<2>();
    p.stats = pr.stats;
    for (const auto& [name, runs] : pr.runs)
      for (const auto& run : runs) {
        RunRecord<2> r;
        r.path = run.path.leftCols<2>();
        r.maxOccupancyTrace = run.maxOccupancyTrace;
        p.runs[name].push_back(std::move(r));
      }
    flat.pairs.push_back(std::move(p));
  }
  return writeComparisonFigureData(flat, io::HorizontalSlice(field, z), dir, options);
}

template struct ComparisonOptions<2>;
template struct ComparisonOptions<3>;

#define SFGMP_INSTANTIATE(D)                                                                   \
  template PlannerStats summarize<D>(const std::vector<const RunRecord<D>*>&);                 \
  template Comparison<D> runComparison<D>(const OccupancyField<D>&,                            \
                                          const std::vector<StartGoal<D>>&,                    \
                                          const ComparisonOptions<D>&, const ComparisonProgress&); \
  template std::string comparisonJson<D>(const Comparison<D>&);                                \
  template std::string comparisonTable<D>(const Comparison<D>&);                              \
  template std::optional<SfgmpVersusBaselines> sfgmpVersusBaselines<D>(const Comparison<D>&,   \
                                                                       double);
SFGMP_INSTANTIATE(2)
SFGMP_INSTANTIATE(3)
#undef SFGMP_INSTANTIATE

}  // namespace sfgmp::experiments
