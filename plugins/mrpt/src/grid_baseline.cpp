/// \file grid_baseline.cpp
/// \brief COccupancyGridMap2D fed sfgmp laser scans.

#include "sfgmp/mrpt/grid_baseline.hpp"

#include "sfgmp/mrpt/scan_conversion.hpp"
#include "sfgmp/statistics.hpp"

#include <mrpt/obs/CObservation2DRangeScan.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>
#include <thread>

namespace sfgmp::mrpt {
namespace {

using Clock = std::chrono::steady_clock;

double seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

}  // namespace

OccupancyGridBaseline::OccupancyGridBaseline(const Box<2>& bounds,
                                             const GridBaselineOptions& options)
    : options_(options) {
  options.validate();
  if (!bounds.lo.allFinite() || !bounds.hi.allFinite() ||
      !(bounds.hi.array() > bounds.lo.array()).all())
    throw InvalidArgument("OccupancyGridBaseline: empty or non-finite bounds");
  grid_.setSize(static_cast<float>(bounds.lo.x()), static_cast<float>(bounds.hi.x()),
                static_cast<float>(bounds.lo.y()), static_cast<float>(bounds.hi.y()),
                static_cast<float>(options.resolution), 0.5f);
  auto& io = grid_.insertionOptions;
  io.maxDistanceInsertion = static_cast<float>(options.rangeLimit);
  io.considerInvalidRangesAsFreeSpace = options.invalidRangesAsFree;
  io.maxOccupancyUpdateCertainty = static_cast<float>(options.updateCertainty);
}

double OccupancyGridBaseline::insert(const std::vector<LaserScan>& scans) {
  mrpt::obs::CObservation2DRangeScan obs;
  mrpt::poses::CPose2D pose;
  double spent = 0;
  for (size_t i = 0; i < scans.size(); ++i) {
    const std::string what = "OccupancyGridBaseline: scan " + std::to_string(i);
    toMrptScan(scans[i], obs, pose, 1e-5, what.c_str());
    const size_t n = obs.getScanSize();
    if (options_.exactBeamAngles && n > 1) {
      // MRPT 2.5's grid insertion spaces beams aperture / N apart from -aperture / 2, while
      // getScanAngle (and toMrptScan) spaces them aperture / (N - 1): widen the aperture and turn
      // the sensor by half a step so that the rays MRPT traces are the scan's true beams.
      const double step = (scans[i].angles.back() - scans[i].angles.front()) /
                          static_cast<double>(n - 1);
      obs.aperture = static_cast<float>(std::abs(step) * static_cast<double>(n));
      obs.sensorPose = mrpt::poses::CPose3D(0, 0, 0, obs.sensorPose.yaw() + 0.5 * step, 0, 0);
    }
    const auto t0 = Clock::now();
    const bool inserted = grid_.insertObservation(obs, mrpt::poses::CPose3D(pose));
    spent += seconds(t0, Clock::now());
    if (inserted) ++insertedScans_;
  }
  insertionSeconds_ += spent;
  return spent;
}

void OccupancyGridBaseline::probabilities(const Eigen::Ref<const PointSet<2>>& points,
                                          Eigen::Ref<Eigen::VectorXd> p) const {
  if (p.size() != points.rows())
    throw InvalidArgument("OccupancyGridBaseline::probabilities: " +
                          std::to_string(points.rows()) + " points but an output of size " +
                          std::to_string(p.size()));
  for (Eigen::Index i = 0; i < points.rows(); ++i)
    p[i] = 1.0 - grid_.getPos(static_cast<float>(points(i, 0)), static_cast<float>(points(i, 1)));
}

Eigen::VectorXd OccupancyGridBaseline::probabilities(
    const Eigen::Ref<const PointSet<2>>& points) const {
  Eigen::VectorXd p(points.rows());
  probabilities(points, p);
  return p;
}

double OccupancyGridBaseline::lookupsPerSecond(const Eigen::Ref<const PointSet<2>>& points,
                                               int threads, int repeats) const {
  if (threads < 1) throw InvalidArgument("lookupsPerSecond: threads must be >= 1");
  if (repeats < 1) throw InvalidArgument("lookupsPerSecond: repeats must be >= 1");
  const Eigen::Index n = points.rows();
  if (n == 0) throw InvalidArgument("lookupsPerSecond: no points");
  std::vector<double> times;
  std::vector<double> sums(static_cast<size_t>(threads), 0.0);
  for (int r = 0; r < repeats; ++r) {
    const auto t0 = Clock::now();
    auto work = [&](int t) {
      const Eigen::Index lo = n * t / threads, hi = n * (t + 1) / threads;
      double s = 0;
      for (Eigen::Index i = lo; i < hi; ++i)
        s += 1.0 - grid_.getPos(static_cast<float>(points(i, 0)), static_cast<float>(points(i, 1)));
      sums[static_cast<size_t>(t)] += s;  // keeps the loop from being optimised away
    };
    if (threads == 1) {
      work(0);
    } else {
      std::vector<std::thread> pool;
      for (int t = 0; t < threads; ++t) pool.emplace_back(work, t);
      for (auto& th : pool) th.join();
    }
    times.push_back(seconds(t0, Clock::now()));
  }
  const double typical = median(times);
  volatile double sink = 0;
  for (double s : sums) sink = sink + s;
  return typical > 0 ? static_cast<double>(n) / typical : 0.0;
}

double GridOccupancyField::occupancy(const Vec<2>& x) const {
  const int cx = grid_.x2idx(x.x()), cy = grid_.y2idx(x.y());
  if (cx < 0 || cy < 0 || cx >= static_cast<int>(grid_.getSizeX()) ||
      cy >= static_cast<int>(grid_.getSizeY()))
    return 0.5;
  return 1.0 - grid_.getCell(cx, cy);
}

double GridOccupancyField::occupancy(const Vec<2>& x, Vec<2>& gradient) const {
  gradient.setZero();
  return occupancy(x);
}

Box<2> GridOccupancyField::bounds() const {
  return {Vec<2>(grid_.getXMin(), grid_.getYMin()), Vec<2>(grid_.getXMax(), grid_.getYMax())};
}

}  // namespace sfgmp::mrpt
