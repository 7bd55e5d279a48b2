/// \file test_rawlog.cpp
/// \brief Rawlog import and export (both formats) and simple maps: round trips against known
/// poses and ranges (read back by MRPT itself as well as by us), and malformed files rejected
/// with a message naming them.

#include "../io/test_support.hpp"
#include "fixtures/paths.hpp"
#include "fixtures/worlds.hpp"
#include "sfgmp/io/carmen.hpp"
#include "sfgmp/mrpt/rawlog.hpp"
#include "sfgmp/mrpt/scan_conversion.hpp"

#include <gtest/gtest.h>
#include <mrpt/io/CFileGZOutputStream.h>
#include <mrpt/io/CFileOutputStream.h>
#include <mrpt/maps/CSimpleMap.h>
#include <mrpt/maps/CSimplePointsMap.h>
#include <mrpt/obs/CActionCollection.h>
#include <mrpt/obs/CActionRobotMovement2D.h>
#include <mrpt/obs/CObservationComment.h>
#include <mrpt/obs/CObservationOdometry.h>
#include <mrpt/obs/CObservationRobotPose.h>
#include <mrpt/obs/CRawlog.h>
#include <mrpt/obs/CSensoryFrame.h>
#include <mrpt/serialization/CArchive.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using sfgmp::LaserScan;
using sfgmp::test::kPi;

namespace {

class RawlogTest : public ::testing::Test {
 protected:
  // A folder of this run's own: another test run on the machine writes the same names.
  std::string path(const std::string& name) const { return dir_.file(name); }

  const sfgmp::test::TempDir dir_;
};

// Intel-like scans: 180 beams 1 degree apart from -90 degrees (asymmetric about the heading),
// a few no-return beams, timestamps from 32.9 s.
std::vector<LaserScan> intelLikeScans(int n) {
  sfgmp::test::Room room;
  room.half = 6;
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> pos(-3, 3), ang(-kPi, kPi);
  std::vector<LaserScan> scans;
  for (int k = 0; k < n; ++k) {
    LaserScan s = sfgmp::test::scanRoom(room, pos(rng), pos(rng), ang(rng), 180, -kPi / 2,
                                        kPi / 2 - kPi / 180, 81.83);
    for (int i = 7 * k; i < 180; i += 37) s.ranges[static_cast<size_t>(i)] = 81.83;  // no return
    s.timestamp = 32.9 + 0.5 * k;
    scans.push_back(s);
  }
  return scans;
}

// Beam i's world heading.
double heading(const LaserScan& s, size_t i) { return s.theta + s.angles[i]; }

double angleDiff(double a, double b) { return std::remainder(a - b, 2 * kPi); }

void expectSameScans(const std::vector<LaserScan>& a, const std::vector<LaserScan>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (size_t k = 0; k < a.size(); ++k) {
    EXPECT_NEAR(a[k].x, b[k].x, 1e-9) << k;
    EXPECT_NEAR(a[k].y, b[k].y, 1e-9) << k;
    EXPECT_NEAR(a[k].timestamp, b[k].timestamp, 1e-6) << k;
    EXPECT_NEAR(a[k].maxRange, b[k].maxRange, 1e-5) << k;
    ASSERT_EQ(a[k].ranges.size(), b[k].ranges.size());
    for (size_t i = 0; i < a[k].ranges.size(); ++i) {
      EXPECT_NEAR(angleDiff(heading(a[k], i), heading(b[k], i)), 0.0, 2e-6) << k << " " << i;
      const bool noReturnA = a[k].ranges[i] >= a[k].maxRange;
      const bool noReturnB = b[k].ranges[i] >= b[k].maxRange;
      EXPECT_EQ(noReturnA, noReturnB) << k << " " << i;
      if (!noReturnA) {
        EXPECT_NEAR(a[k].ranges[i], b[k].ranges[i], 1e-6 * a[k].ranges[i] + 1e-6);
      }
    }
  }
}

mrpt::obs::CObservation2DRangeScan::Ptr mrptScan(const LaserScan& s,
                                                 const mrpt::poses::CPose3D& sensorPose) {
  auto o = mrpt::obs::CObservation2DRangeScan::Create();
  mrpt::poses::CPose2D ignored;
  sfgmp::mrpt::toMrptScan(s, *o, ignored);
  o->sensorPose = sensorPose;
  o->sensorLabel = "LASER";
  return o;
}

}  // namespace

TEST_F(RawlogTest, WriteThenReadReproducesPosesAndRanges) {
  const auto scans = intelLikeScans(6);
  const std::string file = path("intel.rawlog");
  sfgmp::mrpt::writeRawlogScans(scans, file);
  EXPECT_TRUE(fs::exists(file));
  const auto back = sfgmp::mrpt::readRawlogScans(file);
  expectSameScans(scans, back);
  // Nothing but the file itself was left in the folder (the temporary was renamed).
  int entries = 0;
  for (const auto& e : fs::directory_iterator(dir_.path())) (void)e, ++entries;
  EXPECT_EQ(entries, 1);
  // Uncompressed (level 0) reads the same.
  sfgmp::mrpt::RawlogWriteOptions plain;
  plain.compression = 0;
  sfgmp::mrpt::writeRawlogScans(scans, path("plain.rawlog"), plain);
  expectSameScans(scans, sfgmp::mrpt::readRawlogScans(path("plain.rawlog")));
}

// The CARMEN fixture (FLASER with PARAM fov 180 / resolution 1, and ROBOTLASER1), read by our
// CARMEN reader: the oracle for what MRPT must be given.
std::vector<LaserScan> carmenRoomScans() {
  const auto log =
      sfgmp::io::readCarmenLog(sfgmp::test::dataDir() + "/carmen/room.log");
  EXPECT_GE(log.scans.size(), 4u);
  return log.scans;
}

// `mrpt` (an MRPT scan at robot pose `robot`) is the same scan as `s`: pose, beam directions in
// the world (MRPT's own getScanAngle), ranges, no-return flags, timestamp.
void expectSameAsMrpt(const LaserScan& s, const mrpt::obs::CObservation2DRangeScan& mrpt,
                      const mrpt::poses::CPose3D& robot, const std::string& what) {
  const mrpt::poses::CPose3D sensor = robot + mrpt.sensorPose;
  EXPECT_NEAR(sensor.x(), s.x, 1e-9) << what;
  EXPECT_NEAR(sensor.y(), s.y, 1e-9) << what;
  ASSERT_EQ(mrpt.getScanSize(), s.ranges.size()) << what;
  const size_t n = s.ranges.size();
  EXPECT_NEAR(mrpt.aperture, std::abs(s.angles.back() - s.angles.front()), 1e-5) << what;
  EXPECT_EQ(mrpt.rightToLeft, s.angles.back() > s.angles.front()) << what;
  for (size_t i = 0; i < n; ++i) {
    EXPECT_NEAR(angleDiff(sensor.yaw() + mrpt.getScanAngle(i), heading(s, i)), 0, 1e-5)
        << what << " beam " << i;
    const bool valid = s.ranges[i] < s.maxRange;
    EXPECT_EQ(mrpt.getScanRangeValidity(i), valid) << what << " beam " << i;
    if (valid) {
      EXPECT_NEAR(mrpt.getScanRange(i), s.ranges[i], 1e-5) << what << " beam " << i;
    }
  }
  EXPECT_NEAR(mrpt::Clock::toDouble(mrpt.timestamp), s.timestamp, 1e-6) << what;
}

TEST_F(RawlogTest, SimplemapHoldsTheCarmenScansAsMrptReadsThem) {
  const auto scans = carmenRoomScans();
  const std::string file = path("room.simplemap");
  sfgmp::mrpt::writeSimplemap(scans, file);
  // MRPT's own reader: one keyframe per scan, in order, each the CARMEN reader's scan.
  mrpt::maps::CSimpleMap map;
  ASSERT_TRUE(map.loadFromFile(file));
  ASSERT_EQ(map.size(), scans.size());
  for (size_t k = 0; k < scans.size(); ++k) {
    const auto [pose, frame] = map.get(k);
    ASSERT_TRUE(pose && frame);
    ASSERT_EQ(frame->size(), 1u);
    const auto scan = frame->getObservationByClass<mrpt::obs::CObservation2DRangeScan>();
    ASSERT_TRUE(scan);
    expectSameAsMrpt(scans[k], *scan, pose->getMeanVal(), "keyframe " + std::to_string(k));
  }
  // And ours gives the scans back.
  expectSameScans(scans, sfgmp::mrpt::readSimplemapScans(file));
  // Not a simple map: named.
  sfgmp::mrpt::writeRawlogScans(scans, path("room.rawlog"));
  try {
    sfgmp::mrpt::readSimplemapScans(path("room.rawlog"));
    ADD_FAILURE() << "a rawlog was read as a simple map";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("room.rawlog"), std::string::npos) << e.what();
  }
}

TEST_F(RawlogTest, ActionsFormatCarriesOdometryFromConsecutivePoses) {
  const auto scans = carmenRoomScans();
  const std::string file = path("actions.rawlog");
  sfgmp::mrpt::RawlogWriteOptions o;
  o.format = sfgmp::mrpt::RawlogFormat::ActionsSensoryFrames;
  sfgmp::mrpt::writeRawlogScans(scans, file, o);
  // MRPT's reader sees action / sensory-frame pairs; composing the odometry increments from the
  // origin gives every robot pose.
  mrpt::obs::CRawlog rawlog;
  ASSERT_TRUE(rawlog.loadFromRawLogFile(file));
  ASSERT_EQ(rawlog.size(), 2 * scans.size());
  mrpt::poses::CPose2D robot;
  for (size_t k = 0; k < scans.size(); ++k) {
    const auto actions = rawlog.getAsAction(2 * k);
    const auto frame = rawlog.getAsObservations(2 * k + 1);
    ASSERT_TRUE(actions && frame);
    const auto motion = actions->getBestMovementEstimation();
    ASSERT_TRUE(motion);
    robot = robot + motion->rawOdometryIncrementReading;
    EXPECT_NEAR(mrpt::Clock::toDouble(motion->timestamp), scans[k].timestamp, 1e-6);
    const auto scan = frame->getObservationByClass<mrpt::obs::CObservation2DRangeScan>();
    ASSERT_TRUE(scan);
    expectSameAsMrpt(scans[k], *scan, mrpt::poses::CPose3D(robot), "frame " + std::to_string(k));
  }
  expectSameScans(scans, sfgmp::mrpt::readRawlogScans(file));
  EXPECT_EQ(sfgmp::mrpt::rawlogFormatFromString("actions"), o.format);
  EXPECT_EQ(sfgmp::mrpt::toString(o.format), "actions");
  EXPECT_THROW(sfgmp::mrpt::rawlogFormatFromString("frames"), sfgmp::InvalidArgument);
}

TEST_F(RawlogTest, ActionsObservationsFormatIntegratesOdometryIncrements) {
  const auto scans = intelLikeScans(4);
  const mrpt::poses::CPose3D sensorPose(0.25, -0.1, 0.3, 0.2, 0, 0);
  const mrpt::poses::CPose2D start(1.0, -2.0, 0.5);
  const std::vector<mrpt::poses::CPose2D> increments = {
      {0.5, 0.0, 0.1}, {0.3, 0.2, -0.4}, {1.0, -0.5, 1.2}, {0.0, 0.0, 0.0}};
  mrpt::obs::CRawlog log;
  mrpt::obs::CObservationComment comment;
  comment.text = "synthetic";
  log.insert(mrpt::serialization::CSerializable::Ptr(
      std::make_shared<mrpt::obs::CObservationComment>(comment)));
  std::vector<mrpt::poses::CPose2D> truth;
  mrpt::poses::CPose2D pose = start;
  for (size_t k = 0; k < scans.size(); ++k) {
    mrpt::obs::CActionCollection acts;
    mrpt::obs::CActionRobotMovement2D move;
    move.computeFromOdometry(increments[k],
                             mrpt::obs::CActionRobotMovement2D::TMotionModelOptions());
    acts.insert(move);
    log.insert(acts);
    pose = pose + increments[k];
    truth.push_back(pose);
    mrpt::obs::CSensoryFrame frame;
    frame.insert(mrptScan(scans[k], sensorPose));
    auto odo = mrpt::obs::CObservationOdometry::Create();  // ignored in this format
    odo->odometry = mrpt::poses::CPose2D(100, 100, 0);
    frame.insert(odo);
    log.insert(frame);
  }
  const std::string file = path("actions.rawlog");
  ASSERT_TRUE(log.saveToRawLogFile(file));

  sfgmp::mrpt::RawlogImportOptions options;
  options.initialX = start.x();
  options.initialY = start.y();
  options.initialPhi = start.phi();
  const auto read = sfgmp::mrpt::readRawlogScans(file, options);
  ASSERT_EQ(read.size(), scans.size());
  for (size_t k = 0; k < read.size(); ++k) {
    const mrpt::poses::CPose3D sensor = mrpt::poses::CPose3D(truth[k]) + sensorPose;
    EXPECT_NEAR(read[k].x, sensor.x(), 1e-9);
    EXPECT_NEAR(read[k].y, sensor.y(), 1e-9);
    // The beams keep their directions relative to the sensor.
    for (size_t i = 0; i < read[k].angles.size(); i += 30)
      EXPECT_NEAR(angleDiff(heading(read[k], i),
                            sensor.yaw() + scans[k].angles[i] - 0.5 * (scans[k].angles.front() +
                                                                      scans[k].angles.back())),
                  0.0, 2e-6);
  }

  // The same log stored as one serialised CRawlog object reads the same.
  const std::string whole = path("whole.rawlog");
  {
    mrpt::io::CFileGZOutputStream out(whole);
    auto archive = mrpt::serialization::archiveFrom(out);
    archive << log;
  }
  const auto again = sfgmp::mrpt::readRawlogScans(whole, options);
  ASSERT_EQ(again.size(), read.size());
  for (size_t k = 0; k < read.size(); ++k) EXPECT_NEAR(again[k].x, read[k].x, 1e-12);
}

TEST_F(RawlogTest, ObservationsOnlyFormatUsesTheLatestPose) {
  const auto scans = intelLikeScans(3);
  const mrpt::poses::CPose2D odoPose(1, 2, 0.3), robotPose(-4, 1, -1.0);
  const std::string file = path("obs.rawlog");
  {
    mrpt::io::CFileGZOutputStream out(file);
    auto a = mrpt::serialization::archiveFrom(out);
    a << *mrptScan(scans[0], mrpt::poses::CPose3D());  // before any pose
    mrpt::obs::CObservationOdometry odo;
    odo.odometry = odoPose;
    a << odo;
    mrpt::obs::CObservationRobotPose rp;
    rp.pose.mean = mrpt::poses::CPose3D(robotPose);
    a << rp;
    a << *mrptScan(scans[1], mrpt::poses::CPose3D());
    auto other = mrptScan(scans[2], mrpt::poses::CPose3D());
    other->sensorLabel = "REAR";
    a << *other;
  }
  using sfgmp::mrpt::PoseSource;
  sfgmp::mrpt::RawlogImportOptions o;
  auto read = sfgmp::mrpt::readRawlogScans(file, o);
  ASSERT_EQ(read.size(), 3u);
  EXPECT_NEAR(read[0].x, 0.0, 1e-12);  // initial pose
  EXPECT_NEAR(read[1].x, robotPose.x(), 1e-12);
  EXPECT_NEAR(read[1].y, robotPose.y(), 1e-12);

  o.poseSource = PoseSource::Odometry;
  read = sfgmp::mrpt::readRawlogScans(file, o);
  EXPECT_NEAR(read[1].x, odoPose.x(), 1e-12);
  EXPECT_NEAR(read[1].y, odoPose.y(), 1e-12);

  o.requirePose = true;
  o.sensorLabel = "LASER";
  read = sfgmp::mrpt::readRawlogScans(file, o);
  ASSERT_EQ(read.size(), 1u);  // the first has no pose, the last has another label
  EXPECT_NEAR(read[0].x, odoPose.x(), 1e-12);
}

TEST_F(RawlogTest, SensorsMountedUpsideDownAreMirroredAndTiltedOnesSkipped) {
  const auto scans = intelLikeScans(1);
  const std::string file = path("mount.rawlog");
  {
    mrpt::io::CFileGZOutputStream out(file);
    auto a = mrpt::serialization::archiveFrom(out);
    a << *mrptScan(scans[0], mrpt::poses::CPose3D(0, 0, 0, 0, 0, kPi));  // upside down
    a << *mrptScan(scans[0], mrpt::poses::CPose3D(0, 0, 0, 0, 0.3, 0));  // tilted
  }
  const auto read = sfgmp::mrpt::readRawlogScans(file);
  ASSERT_EQ(read.size(), 1u);
  // Rolled by pi, a beam at +a in the sensor frame points at -a in the world.
  const auto& s = read[0];
  const double mid = 0.5 * (scans[0].angles.front() + scans[0].angles.back());
  for (size_t i = 0; i < s.angles.size(); i += 20)
    EXPECT_NEAR(angleDiff(heading(s, i), -(scans[0].angles[i] - mid)), 0.0, 2e-6) << i;
}

TEST_F(RawlogTest, MalformedRawlogsAreRejectedWithTheirName) {
  auto expectError = [](const std::string& file, const std::string& fragment) {
    try {
      sfgmp::mrpt::readRawlogScans(file);
      ADD_FAILURE() << file << " was accepted";
    } catch (const std::runtime_error& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find(file), std::string::npos) << m;
      EXPECT_NE(m.find(fragment), std::string::npos) << m;
    }
  };
  expectError(path("missing.rawlog"), "no such file");

  // A text file (a CARMEN log by mistake).
  {
    std::ofstream(path("carmen.rawlog")) << "FLASER 3 1.0 2.0 3.0 0 0 0 0 0 0 1.0 host 1.0\n";
  }
  expectError(path("carmen.rawlog"), "entry 0");

  // Random bytes.
  {
    std::mt19937 rng(1);
    std::ofstream f(path("noise.rawlog"), std::ios::binary);
    for (int i = 0; i < 4096; ++i) f.put(static_cast<char>(rng() & 0xFF));
  }
  expectError(path("noise.rawlog"), "entry 0");

  // A valid uncompressed rawlog cut in the middle of its third entry.
  const auto scans = intelLikeScans(3);
  const std::string full = path("full.rawlog");
  {
    mrpt::io::CFileOutputStream out(full);
    auto a = mrpt::serialization::archiveFrom(out);
    for (const auto& s : scans) a << *mrptScan(s, mrpt::poses::CPose3D());
  }
  ASSERT_EQ(sfgmp::mrpt::readRawlogScans(full).size(), 3u);
  const auto size = fs::file_size(full);
  fs::copy_file(full, path("cut.rawlog"));
  fs::resize_file(path("cut.rawlog"), size * 5 / 6);
  expectError(path("cut.rawlog"), "entry 2");
  expectError(path("cut.rawlog"), "truncated");

  // A compressed rawlog cut short: an error, never a crash or silently fewer scans.
  sfgmp::mrpt::writeRawlogScans(scans, path("gz.rawlog"));
  fs::copy_file(path("gz.rawlog"), path("gzcut.rawlog"));
  fs::resize_file(path("gzcut.rawlog"), fs::file_size(path("gz.rawlog")) / 2);
  EXPECT_THROW(sfgmp::mrpt::readRawlogScans(path("gzcut.rawlog")), std::runtime_error);

  // A serialised object that is not a rawlog entry.
  {
    mrpt::io::CFileGZOutputStream out(path("points.rawlog"));
    auto a = mrpt::serialization::archiveFrom(out);
    mrpt::maps::CSimplePointsMap points;
    points.insertPoint(1, 2, 3);
    a << points;
  }
  expectError(path("points.rawlog"), "not a rawlog entry");
}

TEST_F(RawlogTest, ScansMrptCannotRepresentAreRefusedBeforeWriting) {
  auto scans = intelLikeScans(3);
  scans[2].angles[5] += 0.01;  // uneven spacing
  try {
    sfgmp::mrpt::writeRawlogScans(scans, path("bad.rawlog"));
    ADD_FAILURE() << "uneven beams were accepted";
  } catch (const sfgmp::InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("scan 2"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(path("bad.rawlog")));
  EXPECT_TRUE(fs::is_empty(dir_.path()));
  scans = intelLikeScans(1);
  scans[0].ranges[3] = std::nan("");
  EXPECT_THROW(sfgmp::mrpt::writeRawlogScans(scans, path("nan.rawlog")), sfgmp::InvalidArgument);
  EXPECT_THROW(sfgmp::mrpt::writeRawlogScans(intelLikeScans(1), path("no/such/dir/x.rawlog")),
               std::runtime_error);
}

// MRPT's deserialisation copies the file's byte into a scan's rightToLeft bool; a corrupt rawlog
// (fuzz/regressions/rawlog/scan_direction_flag_neither_0_nor_1.rawlog) left 254 there, and
// reading that bool was undefined behaviour (UBSan: "load of value 254"). The scan is rejected,
// naming the byte; 0 and 1 keep their meaning.
TEST(ScanConversion, ADirectionFlagHoldingNeitherZeroNorOneIsRejected) {
  mrpt::obs::CObservation2DRangeScan scan;
  scan.aperture = 1.0;
  scan.maxRange = 10;
  scan.resizeScanAndAssign(3, 2.0f, true);
  sfgmp::LaserScan out;
  for (const unsigned char byte : {0, 1}) {
    std::memcpy(&scan.rightToLeft, &byte, 1);
    ASSERT_TRUE(sfgmp::mrpt::fromMrptScan(scan, mrpt::poses::CPose3D(), out));
    EXPECT_NEAR(out.angles[0], byte == 1 ? -0.5 : 0.5, 1e-12);
  }
  const unsigned char corrupt = 254;
  std::memcpy(&scan.rightToLeft, &corrupt, 1);
  try {
    sfgmp::mrpt::fromMrptScan(scan, mrpt::poses::CPose3D(), out);
    FAIL() << "a rightToLeft byte of 254 was accepted";
  } catch (const sfgmp::InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("rightToLeft flag holds byte 254"), std::string::npos)
        << e.what();
  }
}
