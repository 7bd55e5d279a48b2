/// \file test_localization.cpp
/// \brief MRPT's localisation on a CHilbertMap (mrpt-slam): the particle filter
/// (CMonteCarloLocalization2D) converges in the fixture room from a start off by 0.5 m and 10
/// degrees with noisy odometry; ICP (Levenberg-Marquardt and classic) aligns a scan with the
/// map's boundary points (getAsSimplePointsMap).

#include "fixtures/worlds.hpp"
#include "sfgmp/mrpt/CHilbertMap.h"
#include "sfgmp/mrpt/scan_conversion.hpp"

#include <gtest/gtest.h>
#include <mrpt/bayes/CParticleFilter.h>
#include <mrpt/obs/CActionCollection.h>
#include <mrpt/obs/CActionRobotMovement2D.h>
#include <mrpt/obs/CSensoryFrame.h>
#include <mrpt/maps/CSimplePointsMap.h>
#include <mrpt/random/RandomGenerators.h>
#include <mrpt/slam/CICP.h>
#include <mrpt/slam/CMonteCarloLocalization2D.h>

#include <cmath>
#include <memory>
#include <random>
#include <vector>

namespace {

using sfgmp::test::kPi;

using sfgmp::test::roomWithBox;

// 180-degree scans of 180 beams, as a planar lidar on the robot sees the room.
sfgmp::LaserScan scanAt(const sfgmp::test::Room& room, const mrpt::poses::CPose2D& p) {
  return sfgmp::test::scanRoom(room, p.x(), p.y(), p.phi(), 180, -kPi / 2, kPi / 2 - kPi / 180);
}

}  // namespace

TEST(MonteCarloLocalization, ConvergesOnAHilbertMapOfTheFixtureRoom) {
  const sfgmp::test::Room room = roomWithBox();
  // The map: full-circle scans from a few poses, inserted as MRPT observations.
  sfgmp::HilbertMapOptions o;
  o.gamma = 40;
  o.spacing = 0.2;
  sfgmp::Box<2> extent;
  extent.lo = sfgmp::Vec<2>(-6, -6);
  extent.hi = sfgmp::Vec<2>(6, 6);
  auto map = std::make_shared<sfgmp::mrpt::CHilbertMap>(o, extent);
  map->insertionOptions.freePerMetre = 2;
  map->insertionOptions.passes = 3;
  for (const auto& s : sfgmp::test::roomScans(
           room, {{0, 0}, {2.5, 2.5}, {-2.5, 2.5}, {-2.5, -2.5}, {2.5, -2.5}, {3, 0}, {-3, 0}})) {
    mrpt::obs::CObservation2DRangeScan obs;
    mrpt::poses::CPose2D pose;
    sfgmp::mrpt::toMrptScan(s, obs, pose);
    ASSERT_TRUE(map->insertObservation(obs, mrpt::poses::CPose3D(pose)));
  }

  // The trajectory: a loop around the box, 0.15 m steps.
  std::vector<mrpt::poses::CPose2D> truth;
  for (int k = 0; k < 80; ++k) {
    const double a = 2 * kPi * k / 80;
    truth.emplace_back(0.5 + 2.8 * std::cos(a), 2.8 * std::sin(a), a + kPi / 2);
  }
  // Odometry: the true increments with seeded noise (3 cm, 1 degree per step).
  std::mt19937 rng(5);
  std::normal_distribution<double> n(0, 1);
  mrpt::obs::CActionRobotMovement2D::TMotionModelOptions motion;
  motion.gaussianModel.minStdXY = 0.05;
  motion.gaussianModel.minStdPHI = 2 * kPi / 180;

  mrpt::random::getRandomGenerator().randomize(7);
  const int particles = 300;
  mrpt::slam::CMonteCarloLocalization2D pdf(particles);
  // Start off by 0.5 m and 10 degrees, the particles spread by as much.
  const mrpt::poses::CPose2D start(truth[0].x() + 0.3, truth[0].y() - 0.4,
                                   truth[0].phi() + 10 * kPi / 180);
  for (auto& p : pdf.m_particles) {
    p.d = mrpt::math::TPose2D(start.x() + 0.5 * n(rng), start.y() + 0.5 * n(rng),
                              start.phi() + 10 * kPi / 180 * n(rng));
    p.log_w = 0;
  }
  pdf.options.metricMap = map;
  mrpt::bayes::CParticleFilter pf;
  pf.m_options.PF_algorithm = mrpt::bayes::CParticleFilter::pfStandardProposal;
  pf.m_options.resamplingMethod = mrpt::bayes::CParticleFilter::prSystematic;
  pf.setVerbosityLevel(mrpt::system::LVL_ERROR);

  const mrpt::poses::CPose2D initial = pdf.getMeanVal();
  const double initialError = std::hypot(initial.x() - truth[0].x(), initial.y() - truth[0].y());
  EXPECT_GT(initialError, 0.3);

  std::vector<double> position, heading;
  for (size_t k = 0; k < truth.size(); ++k) {
    mrpt::poses::CPose2D increment = k == 0 ? mrpt::poses::CPose2D() : truth[k] - truth[k - 1];
    if (k > 0)
      increment = increment + mrpt::poses::CPose2D(0.03 * n(rng), 0.03 * n(rng),
                                                   kPi / 180 * n(rng));
    mrpt::obs::CActionRobotMovement2D move;
    move.computeFromOdometry(increment, motion);
    mrpt::obs::CActionCollection actions;
    actions.insert(move);
    auto obs = mrpt::obs::CObservation2DRangeScan::Create();
    mrpt::poses::CPose2D sensor;
    sfgmp::mrpt::toMrptScan(scanAt(room, truth[k]), *obs, sensor);
    mrpt::obs::CSensoryFrame frame;
    frame.insert(obs);
    pf.executeOn(pdf, &actions, &frame);
    const mrpt::poses::CPose2D est = pdf.getMeanVal();
    position.push_back(std::hypot(est.x() - truth[k].x(), est.y() - truth[k].y()));
    heading.push_back(std::abs(std::remainder(est.phi() - truth[k].phi(), 2 * kPi)));
  }
  // Converged: the second half of the loop is tracked to a few centimetres and a degree or two,
  // far below the initial error.
  double worst = 0, worstHeading = 0;
  for (size_t k = truth.size() / 2; k < truth.size(); ++k) {
    worst = std::max(worst, position[k]);
    worstHeading = std::max(worstHeading, heading[k]);
  }
  EXPECT_LT(worst, 0.1);
  EXPECT_LT(worstHeading, 3 * kPi / 180);
}

TEST(IcpOnAHilbertMap, LevenbergMarquardtAlignsAScanWithItsBoundaryPoints) {
  const sfgmp::test::Room room = roomWithBox();
  const sfgmp::HilbertMapOptions o;  // the defaults: 0.1 m spacing, gamma 60
  sfgmp::Box<2> extent;
  extent.lo = sfgmp::Vec<2>(-6, -6);
  extent.hi = sfgmp::Vec<2>(6, 6);
  sfgmp::mrpt::CHilbertMap map(o, extent);
  map.insertionOptions.freePerMetre = 2;
  map.insertionOptions.passes = 3;
  for (const auto& s :
       sfgmp::test::roomScans(room, {{0, 0}, {2.5, 2.5}, {-2.5, 2.5}, {-2.5, -2.5}, {2.5, -2.5}})) {
    mrpt::obs::CObservation2DRangeScan obs;
    mrpt::poses::CPose2D pose;
    sfgmp::mrpt::toMrptScan(s, obs, pose);
    ASSERT_TRUE(map.insertObservation(obs, mrpt::poses::CPose3D(pose)));
  }
  // A new scan, as points in the robot's frame.
  const mrpt::poses::CPose2D truth(-1.2, 1.6, 0.7);
  const sfgmp::LaserScan scan = scanAt(room, truth);
  mrpt::maps::CSimplePointsMap local;
  for (size_t i = 0; i < scan.ranges.size(); ++i)
    local.insertPoint(static_cast<float>(scan.ranges[i] * std::cos(scan.angles[i])),
                      static_cast<float>(scan.ranges[i] * std::sin(scan.angles[i])), 0.0f);
  for (const auto algorithm : {mrpt::slam::icpLevenbergMarquardt, mrpt::slam::icpClassic}) {
    mrpt::slam::CICP icp;
    icp.options.ICP_algorithm = algorithm;
    icp.options.maxIterations = 200;
    const mrpt::poses::CPose2D guess = truth + mrpt::poses::CPose2D(0.15, -0.1, 3 * kPi / 180);
    const auto estimate = icp.Align(map.getAsSimplePointsMap(), &local, guess);
    ASSERT_TRUE(estimate);
    const mrpt::poses::CPose2D est = estimate->getMeanVal();
    EXPECT_LT(std::hypot(est.x() - truth.x(), est.y() - truth.y()), 0.05) << est.asString();
    EXPECT_LT(std::abs(std::remainder(est.phi() - truth.phi(), 2 * kPi)), kPi / 180)
        << est.asString();
  }
}
