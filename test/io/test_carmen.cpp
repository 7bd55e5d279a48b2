/// \file test_carmen.cpp
/// \brief The CARMEN reader on synthetic logs with known geometry, malformed and truncated
/// input, lenient mode, and the real Intel-Lab log.

#include "fixtures/paths.hpp"
#include "sfgmp/dataset.hpp"
#include "sfgmp/io/carmen.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

namespace sfgmp::io {
namespace {

constexpr double kDeg = M_PI / 180.0;

std::string num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

// An FLASER line with the given ranges and pose; ipc and logger timestamps differ on purpose.
std::string flaser(const std::vector<double>& ranges, double x, double y, double theta,
                   double timestamp = 12.5) {
  std::string line = "FLASER " + std::to_string(ranges.size());
  for (double r : ranges) line += " " + num(r);
  line += " " + num(x) + " " + num(y) + " " + num(theta) + " " + num(x) + " " + num(y) + " " +
          num(theta) + " " + num(timestamp) + " pippo " + num(timestamp + 100) + "\n";
  return line;
}

CarmenLog parse(const std::string& text, const CarmenOptions& options = {}) {
  std::istringstream in(text);
  return readCarmenLog(in, "mem.log", options);
}

// The message of the std::runtime_error thrown by parsing `text` ("" when nothing is thrown).
std::string parseError(const std::string& text, const CarmenOptions& options = {}) {
  try {
    parse(text, options);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(Carmen, IntelGeometryWithoutParam) {
  std::vector<double> ranges(180);
  for (int i = 0; i < 180; ++i) ranges[static_cast<std::size_t>(i)] = 1.0 + 0.01 * i;
  ranges[7] = 81.83;  // Intel's "no return"
  const CarmenLog log = parse(flaser(ranges, 1.5, -2.25, 0.75, 32.9068));
  ASSERT_EQ(log.scans.size(), 1u);
  const LaserScan& s = log.scans[0];
  EXPECT_EQ(s.x, 1.5);
  EXPECT_EQ(s.y, -2.25);
  EXPECT_EQ(s.theta, 0.75);
  EXPECT_EQ(s.timestamp, 32.9068);  // the message's own (ipc) timestamp, not the logger's
  ASSERT_EQ(s.angles.size(), 180u);
  ASSERT_EQ(s.ranges.size(), 180u);
  for (int i = 0; i < 180; ++i) {
    // The rule for Intel: beam i at theta + (i - 90) degrees.
    EXPECT_NEAR(s.angles[static_cast<std::size_t>(i)], (i - 90) * kDeg, 1e-12) << "beam " << i;
    EXPECT_EQ(s.ranges[static_cast<std::size_t>(i)], ranges[static_cast<std::size_t>(i)]);
  }
  EXPECT_EQ(s.angles[90], 0.0);
  EXPECT_EQ(s.maxRange, 80.0);
  EXPECT_GE(s.ranges[7], s.maxRange);  // no return
  EXPECT_LT(s.ranges[179], s.maxRange);
  EXPECT_EQ(log.scanLines, std::vector<long>{1});
}

TEST(Carmen, GeneralRuleSpans180Degrees) {
  const CarmenLog log = parse(flaser({1, 2, 3, 4}, 0, 0, 0));
  ASSERT_EQ(log.scans.size(), 1u);
  const std::vector<double> expected = {-90 * kDeg, -45 * kDeg, 0.0, 45 * kDeg};
  for (std::size_t i = 0; i < 4; ++i) EXPECT_NEAR(log.scans[0].angles[i], expected[i], 1e-15);
}

TEST(Carmen, ParamFovResolutionAndMaxRange) {
  const std::vector<double> ranges(201, 3.0);
  const std::string text =
      "# CARMEN Logfile\n"
      "PARAM laser_front_laser_fov 100\n"
      "PARAM laser_front_laser_resolution 0.5 1234.5 nohost 1234.6\n"  // new-style PARAM line
      "PARAM robot_front_laser_max 50.0\n" +
      flaser(ranges, 0, 0, 0);
  const CarmenLog log = parse(text);
  ASSERT_EQ(log.scans.size(), 1u);
  const LaserScan& s = log.scans[0];
  for (int i = 0; i < 201; ++i)
    EXPECT_NEAR(s.angles[static_cast<std::size_t>(i)], (-50 + 0.5 * i) * kDeg, 1e-12);
  EXPECT_EQ(s.maxRange, 50.0);
  EXPECT_EQ(log.params.at("laser_front_laser_fov"), "100");
  EXPECT_EQ(log.params.at("laser_front_laser_resolution"), "0.5");
  EXPECT_EQ(log.skippedLines, 1);  // the comment
}

TEST(Carmen, ResolutionOnlyCentresNTimesStep) {
  const CarmenLog log = parse("PARAM laser_front_laser_resolution 1\n" +
                              flaser(std::vector<double>(10, 1.0), 0, 0, 0));
  for (int i = 0; i < 10; ++i)
    EXPECT_NEAR(log.scans[0].angles[static_cast<std::size_t>(i)], (-5 + i) * kDeg, 1e-12);
}

TEST(Carmen, ParamAppliesToLaterLinesOnly) {
  const std::string text = flaser({1, 1}, 0, 0, 0) + "PARAM robot_front_laser_max 20\n" +
                           "PARAM laser_front_laser_fov 90\n" + flaser({1, 1}, 0, 0, 0);
  const CarmenLog log = parse(text);
  ASSERT_EQ(log.scans.size(), 2u);
  EXPECT_EQ(log.scans[0].maxRange, 80.0);
  EXPECT_EQ(log.scans[1].maxRange, 20.0);
  EXPECT_NEAR(log.scans[0].angles[1], 0.0, 1e-15);         // 180 / 2 = 90 degree steps
  EXPECT_NEAR(log.scans[1].angles[0], -45 * kDeg, 1e-15);  // fov 90 over 2 beams
  EXPECT_NEAR(log.scans[1].angles[1], 0.0, 1e-15);
  EXPECT_EQ(log.scanLines, (std::vector<long>{1, 4}));
}

TEST(Carmen, OptionsOverrideTheLog) {
  CarmenOptions o;
  o.maxRange = 30;
  o.fovDegrees = 40;
  o.resolutionDegrees = 10;
  const CarmenLog log = parse("PARAM robot_front_laser_max 50\nPARAM laser_front_laser_fov 100\n" +
                                  flaser({1, 1, 1, 1, 1}, 0, 0, 0),
                              o);
  EXPECT_EQ(log.scans[0].maxRange, 30.0);
  for (int i = 0; i < 5; ++i)
    EXPECT_NEAR(log.scans[0].angles[static_cast<std::size_t>(i)], (-20 + 10 * i) * kDeg, 1e-12);
  CarmenOptions d;
  d.defaultMaxRange = 10;
  EXPECT_EQ(parse(flaser({1}, 0, 0, 0), d).scans[0].maxRange, 10.0);
  d.defaultMaxRange = -1;
  EXPECT_THROW(parse(flaser({1}, 0, 0, 0), d), InvalidArgument);
}

TEST(Carmen, RobotLaserUsesLaserPoseAndItsOwnGeometry) {
  // type start fov res max accuracy remission_mode n r... m rem... laser_pose robot_pose
  // tv rv forward side turn timestamp host logger_timestamp
  const std::string line =
      "ROBOTLASER1 0 -1.5 3.0 0.01 30.0 0.01 0 5 1 2 3 30 4 2 0.5 0.7 3 4 0.3 2.9 3.9 0.3 0.1 0.2 "
      "1 1 1 77.25 host 78.5\n";
  const CarmenLog log = parse(line);
  ASSERT_EQ(log.scans.size(), 1u);
  const LaserScan& s = log.scans[0];
  EXPECT_EQ(s.x, 3.0);
  EXPECT_EQ(s.y, 4.0);
  EXPECT_EQ(s.theta, 0.3);
  EXPECT_EQ(s.timestamp, 77.25);
  EXPECT_EQ(s.maxRange, 30.0);
  ASSERT_EQ(s.ranges, (std::vector<double>{1, 2, 3, 30, 4}));
  for (int i = 0; i < 5; ++i)
    EXPECT_NEAR(s.angles[static_cast<std::size_t>(i)], -1.5 + 0.01 * i, 1e-15);
  // No remissions, a zero max range falls back to the default.
  const CarmenLog log0 = parse("ROBOTLASER1 0 -1 2 1 0 0 0 2 1 2 0 0 0 0 0 0 0 0 0 0 0 0 5 h 6\n");
  ASSERT_EQ(log0.scans.size(), 1u);
  EXPECT_EQ(log0.scans[0].maxRange, 80.0);
  EXPECT_NEAR(log0.scans[0].angles[1], 0.0, 1e-15);
  // Wrong count (one remission value missing).
  const std::string bad =
      "ROBOTLASER1 0 -1.5 3.0 0.01 30.0 0.01 0 5 1 2 3 30 4 2 0.5 3 4 0.3 2.9 3.9 0.3 0.1 0.2 1 1 "
      "1 77.25 host 78.5\n";
  EXPECT_NE(parseError(bad).find("mem.log:1: ROBOTLASER1: expected"), std::string::npos)
      << parseError(bad);
}

TEST(Carmen, SkipsKnownAndUnknownMessages) {
  const std::string text =
      "# comment\n"
      "\n"
      "ODOM 0 0 0 0 0 0 0.000246 pippo 0.000246\n"
      "NEFF 15\n"
      "FOOBAR 1 2 3\n" +
      flaser({1, 2, 3}, 0, 0, 0) + "   \r\n";
  const CarmenLog log = parse(text);
  EXPECT_EQ(log.scans.size(), 1u);
  EXPECT_EQ(log.skippedLines, 6);
  EXPECT_EQ(log.malformedLines, 0);
  bool mentionsUnknown = false;
  for (const auto& w : log.warnings) mentionsUnknown |= w.find("FOOBAR") != std::string::npos;
  EXPECT_TRUE(mentionsUnknown);
}

TEST(Carmen, MalformedLinesNameFileAndLine) {
  const std::string good = flaser({1, 2, 3}, 0, 0, 0);
  struct Case {
    std::string line;
    std::string expect;
  };
  const std::vector<Case> cases = {
      {"FLASER 3 1 2x 3 0 0 0 0 0 0 1 h 2\n", "is not a finite number: '2x'"},
      {"FLASER 3 1 2 3 0 0 0 0 0 0 1 h\n", "expected 14 fields"},
      {"FLASER 3 1 2 3 0 0 0 0 0 0 1 h 2 9\n", "expected 14 fields"},
      {"FLASER 3 1 nan 3 0 0 0 0 0 0 1 h 2\n", "'nan'"},
      {"FLASER 3 1 inf 3 0 0 0 0 0 0 1 h 2\n", "'inf'"},
      {"FLASER 3 1 -2 3 0 0 0 0 0 0 1 h 2\n", "negative"},
      {"FLASER -3 1 2 3\n", "not a valid count"},
      {"FLASER x\n", "not a valid count"},
      {"FLASER 99999999999 1\n", "not a valid count"},
      {"FLASER 3 1 2 3 0 0 NaN 0 0 0 1 h 2\n", "theta"},
      {"1.5 2.5 3.5\n", "unrecognised line"},
      {"PARAM robot_front_laser_max abc\n", "robot_front_laser_max"},
      {"PARAM\n", "name is missing"},
  };
  for (const Case& c : cases) {
    const std::string msg = parseError(good + good + c.line + good);
    EXPECT_NE(msg.find("mem.log:3: "), std::string::npos) << c.line << " -> " << msg;
    EXPECT_NE(msg.find(c.expect), std::string::npos) << c.line << " -> " << msg;
  }
}

TEST(Carmen, LenientModeSkipsAndCounts) {
  const std::string good = flaser({1, 2, 3}, 0, 0, 0);
  const std::string text =
      good + "FLASER 3 1 2x 3 0 0 0 0 0 0 1 h 2\n" + good + "FLASER 2 1\n" + "ODOM 1 2 3\n" + good;
  CarmenOptions o;
  o.lenient = true;
  const CarmenLog log = parse(text, o);
  EXPECT_EQ(log.scans.size(), 3u);
  EXPECT_EQ(log.malformedLines, 2);
  EXPECT_EQ(log.skippedLines, 1);
  EXPECT_EQ(log.scanLines, (std::vector<long>{1, 3, 6}));
  bool named = false;
  for (const auto& w : log.warnings) named |= w.find("mem.log:2:") != std::string::npos;
  EXPECT_TRUE(named);
  EXPECT_NE(parseError(text).find("mem.log:2:"), std::string::npos);
}

TEST(Carmen, TruncatedLastLineIsMalformed) {
  std::string text = flaser({1, 2, 3}, 0, 0, 0) + flaser({1, 2, 3}, 0, 0, 0);
  text.pop_back();  // the last line loses its end of line: the file was cut
  EXPECT_NE(parseError(text).find("mem.log:2: last line ends without an end of line"),
            std::string::npos)
      << parseError(text);
  text.resize(text.size() - 7);  // cut inside the timestamps
  EXPECT_NE(parseError(text).find("mem.log:2:"), std::string::npos);
  CarmenOptions o;
  o.lenient = true;
  const CarmenLog log = parse(text, o);
  EXPECT_EQ(log.scans.size(), 1u);
  EXPECT_EQ(log.malformedLines, 1);
}

TEST(Carmen, MissingFileNamesPath) {
  try {
    readCarmenLog("/nonexistent/folder/x.log");
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/folder/x.log"), std::string::npos);
  }
}

// Beam geometry end to end: a sensor inside a 10 m x 10 m square room; each beam's range is the
// exact distance to the wall along the angle the log convention gives, written to a log, read
// back, and turned into points by scansToPoints: every occupied point must lie on a wall and
// every free point strictly inside the room.
TEST(Carmen, BeamGeometryThroughScansToPoints) {
  const double sx = 1.25, sy = -0.5, theta = 30 * kDeg, half = 5.0;
  std::vector<double> ranges(180);
  for (int i = 0; i < 180; ++i) {
    const double a = theta + (i - 90) * kDeg;
    const double c = std::cos(a), s = std::sin(a);
    double t = INFINITY;
    if (c > 0) t = std::min(t, (half - sx) / c);
    if (c < 0) t = std::min(t, (-half - sx) / c);
    if (s > 0) t = std::min(t, (half - sy) / s);
    if (s < 0) t = std::min(t, (-half - sy) / s);
    ranges[static_cast<std::size_t>(i)] = t;
  }
  ranges[45] = 81.83;  // one no-return beam
  const CarmenLog log = parse(flaser(ranges, sx, sy, theta));
  ASSERT_EQ(log.scans.size(), 1u);
  ScanSamplingOptions so;
  so.seed = 3;
  const LabelledPoints<2> pts = scansToPoints(log.scans, so);
  int occupied = 0;
  for (Eigen::Index k = 0; k < pts.size(); ++k) {
    const double x = pts.points(k, 0), y = pts.points(k, 1);
    const double wallDistance =
        std::min({std::abs(std::abs(x) - half), std::abs(std::abs(y) - half)});
    if (pts.labels[k] == 1) {
      ++occupied;
      EXPECT_LT(wallDistance, 1e-9) << "occupied point (" << x << ", " << y << ") is not on a wall";
      EXPECT_LE(std::max(std::abs(x), std::abs(y)), half + 1e-9);
    } else {
      EXPECT_LT(std::max(std::abs(x), std::abs(y)), half) << "free point outside the room";
    }
    EXPECT_EQ(pts.scan[k], 0);
  }
  EXPECT_EQ(occupied, 179);  // every beam but the no-return one
  // And the returns are where the beams point: the first beam (theta - 90 deg) hits at the
  // expected place.
  const double a0 = theta - 90 * kDeg;
  const double hx = sx + ranges[0] * std::cos(a0), hy = sy + ranges[0] * std::sin(a0);
  bool found = false;
  for (Eigen::Index k = 0; k < pts.size(); ++k)
    found |= pts.labels[k] == 1 && std::hypot(pts.points(k, 0) - hx, pts.points(k, 1) - hy) < 1e-9;
  EXPECT_TRUE(found);
}

// The fixture test/data/carmen/room.log: FLASER (with PARAM lines) and ROBOTLASER1 scans taken
// in a closed 6 m x 4 m room, ranges computed exactly from the stated conventions: every return
// must land on a wall, for both message types.
TEST(Carmen, FixtureRoomLogReturnsLieOnTheWalls) {
  const CarmenLog log = readCarmenLog(sfgmp::test::dataDir() + "/carmen/room.log");
  ASSERT_EQ(log.scans.size(), 12u);
  EXPECT_EQ(log.malformedLines, 0);
  EXPECT_EQ(log.skippedLines, 5 + 6 + 1);  // comments, ODOM, NEFF
  int flaser = 0, robotLaser = 0;
  long returns = 0;
  for (const LaserScan& s : log.scans) {
    (s.ranges.size() == 181 ? flaser : robotLaser)++;
    EXPECT_EQ(s.maxRange, 5.0);
    for (std::size_t i = 0; i < s.ranges.size(); ++i) {
      if (s.ranges[i] >= s.maxRange) continue;
      ++returns;
      const double a = s.theta + s.angles[i];
      const double x = s.x + s.ranges[i] * std::cos(a), y = s.y + s.ranges[i] * std::sin(a);
      const double wall = std::min({std::abs(x), std::abs(x - 6), std::abs(y), std::abs(y - 4)});
      EXPECT_LT(wall, 2e-5) << "scan at line " << log.scanLines[&s - log.scans.data()] << " beam "
                            << i;
    }
  }
  EXPECT_EQ(flaser, 6);
  EXPECT_EQ(robotLaser, 6);
  EXPECT_GT(returns, 1000);
  const LabelledPoints<2> pts = scansToPoints(log.scans);
  for (Eigen::Index k = 0; k < pts.size(); ++k) {
    const double x = pts.points(k, 0), y = pts.points(k, 1);
    EXPECT_TRUE(x > -2e-5 && x < 6 + 2e-5 && y > -2e-5 && y < 4 + 2e-5) << x << ", " << y;
  }
  EXPECT_EQ(pts.labels.sum(), returns);
}

TEST(Carmen, IntelLog) {
  const std::string path = test::datasetFile("intel/intel.gfs.log");
  if (path.empty()) GTEST_SKIP() << "dataset folder not found (set SFGMP_DATA)";
  const CarmenLog log = readCarmenLog(path);
  ASSERT_EQ(log.scans.size(), 910u);
  EXPECT_EQ(log.malformedLines, 0);
  EXPECT_EQ(log.skippedLines, 910 + 14541);  // NEFF and ODOM
  long noReturn = 0, beams = 0, backSteps = 0;
  double lastTime = -1;
  for (const LaserScan& s : log.scans) {
    ASSERT_EQ(s.ranges.size(), 180u);
    ASSERT_EQ(s.angles.size(), 180u);
    EXPECT_NEAR(s.angles.front(), -90 * kDeg, 1e-12);
    EXPECT_NEAR(s.angles.back(), 89 * kDeg, 1e-12);
    EXPECT_EQ(s.maxRange, 80.0);
    if (s.timestamp < lastTime) {
      ++backSteps;  // the log itself steps back in time 4 times, by under a second
      EXPECT_GT(s.timestamp, lastTime - 1.0);
    }
    lastTime = s.timestamp;
    for (double r : s.ranges) {
      ++beams;
      if (r >= s.maxRange) {
        ++noReturn;
        EXPECT_EQ(r, 81.83);
      }
    }
  }
  EXPECT_EQ(beams, 163800);
  EXPECT_EQ(backSteps,
            4);  // scans 296, 602, 628, 726 (1-based) have earlier stamps than the one before
  EXPECT_EQ(log.scans[295].timestamp, 940.54);
  EXPECT_EQ(noReturn, 4172);
  EXPECT_NEAR(log.scans.front().timestamp, 32.9068, 1e-9);
  EXPECT_NEAR(log.scans.back().timestamp, 2683.8, 0.05);
  EXPECT_GE(log.scans.back().timestamp - log.scans.front().timestamp, 2600);
}

TEST(Carmen, IntelLogTruncated) {
  const std::string path = test::datasetFile("intel/intel.gfs.log");
  if (path.empty()) GTEST_SKIP() << "dataset folder not found (set SFGMP_DATA)";
  std::string bytes = test::readBytes(path);
  const std::size_t cut = bytes.size() / 2;
  bytes.resize(cut);
  while (bytes.back() == '\n') bytes.pop_back();  // make sure the cut is inside a line
  const long lines = static_cast<long>(std::count(bytes.begin(), bytes.end(), '\n')) + 1;
  std::istringstream in(bytes);
  try {
    readCarmenLog(in, "intel-half.log");
    FAIL() << "a truncated log was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("intel-half.log:" + std::to_string(lines) + ":"),
              std::string::npos)
        << e.what();
  }
  CarmenOptions o;
  o.lenient = true;
  std::istringstream again(bytes);
  const CarmenLog log = readCarmenLog(again, "intel-half.log", o);
  EXPECT_EQ(log.malformedLines, 1);
  EXPECT_GT(log.scans.size(), 300u);
  EXPECT_LT(log.scans.size(), 910u);
}

}  // namespace
}  // namespace sfgmp::io
