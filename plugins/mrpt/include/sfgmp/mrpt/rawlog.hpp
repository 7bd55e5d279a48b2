#pragma once
/// \file rawlog.hpp
/// \brief Laser scans from MRPT rawlogs and simple maps, and scans written as either.

#include "sfgmp/dataset.hpp"
#include "sfgmp/mrpt/scan_conversion.hpp"

#include <mrpt/obs/CActionRobotMovement2D.h>

#include <array>
#include <string>
#include <vector>

namespace sfgmp::mrpt {

/// \brief Where the robot pose of an observations-only rawlog comes from.
enum class PoseSource : int {
  Latest = 0,     ///< the latest CObservationOdometry or CObservationRobotPose, whichever came last
  Odometry = 1,   ///< CObservationOdometry only
  RobotPose = 2,  ///< CObservationRobotPose only (its mean)
};

}  // namespace sfgmp::mrpt

namespace sfgmp {

/// \brief The names of mrpt::PoseSource (options, `.ini`, CLI).
template <>
struct EnumNames<mrpt::PoseSource> {
  static constexpr std::array<std::pair<mrpt::PoseSource, const char*>, 3> values{{
      {mrpt::PoseSource::Latest, "latest"},
      {mrpt::PoseSource::Odometry, "odometry"},
      {mrpt::PoseSource::RobotPose, "robot_pose"},
  }};
};

}  // namespace sfgmp

namespace sfgmp::mrpt {

/// \brief How readRawlogScans interprets a rawlog.
///
/// The format is decided by the first entry that is not a comment:
///  - actions-observations (CActionCollection / CSensoryFrame pairs): the robot pose starts at
///    (initialX, initialY, initialPhi) and is composed with each CActionRobotMovement2D
///    increment (the mean of its poseChange, else its raw odometry increment; a
///    CActionRobotMovement3D is projected to 2D when no 2D movement is present); every
///    CObservation2DRangeScan of the following sensory frame is taken at that pose; pose
///    observations inside the frames are ignored (they would double count the motion);
///  - observations-only (a stream of CObservation): the robot pose is that of the latest pose
///    observation (see PoseSource); scans before the first one use the initial pose, or are
///    skipped when requirePose.
///
/// Fields: OptionTable<mrpt::RawlogImportOptions> below.
struct RawlogImportOptions {
  double initialX = 0;
  double initialY = 0;
  double initialPhi = 0;
  std::string sensorLabel;
  PoseSource poseSource = PoseSource::Latest;
  bool requirePose = false;
  ScanImportOptions scan;

  /// \brief Throws InvalidArgument naming the first option out of range.
  void validate() const;
};

}  // namespace sfgmp::mrpt

namespace sfgmp {

/// \brief The fields of mrpt::RawlogImportOptions.
template <>
struct OptionTable<mrpt::RawlogImportOptions> {
  static constexpr const char* name = "RawlogImportOptions";
  template <class V>
  static void visit(V&& v) {
    using O = mrpt::RawlogImportOptions;
    v(field("initialX", &O::initialX, "m", "starting robot pose x"));
    v(field("initialY", &O::initialY, "m", "starting robot pose y"));
    v(field("initialPhi", &O::initialPhi, "rad", "starting robot heading"));
    v(field("sensorLabel", &O::sensorLabel, "",
            "only scans with this sensorLabel; empty: every 2D scan"));
    v(field("poseSource", &O::poseSource, "",
            "observations-only logs: which pose observations give the robot pose (latest: "
            "odometry or robot pose, whichever came last)"));
    v(field("requirePose", &O::requirePose, "",
            "observations-only logs: skip scans seen before any pose"));
    v(field("scan", &O::scan, "", "beam geometry and the horizontality test"));
  }
};

}  // namespace sfgmp

namespace sfgmp::mrpt {

inline void RawlogImportOptions::validate() const { validateFields(*this); }

/// \brief The 2D laser scans of a rawlog (gzip-compressed or plain), in log order, each seen
/// from the world (sensor pose = robot pose composed with the scan's sensorPose).
///
/// A missing, unreadable, truncated or corrupt file, or one holding something other than a
/// rawlog, throws std::runtime_error naming the file, the entry index and its byte offset.
/// Scans that are not horizontal (see ScanImportOptions) are skipped.
std::vector<LaserScan> readRawlogScans(const std::string& path,
                                       const RawlogImportOptions& options = {});

/// \brief The two layouts of an MRPT rawlog (see MRPT's rawlog format documentation).
enum class RawlogFormat : int {
  /// A stream of observations: per scan a CObservationOdometry holding the robot pose, then the
  /// CObservation2DRangeScan. What most MRPT tools read; rbpf-slam does not.
  ObservationsOnly = 0,
  /// CActionCollection / CSensoryFrame pairs: per scan a CActionRobotMovement2D with the
  /// odometry increment from the previous scan's robot pose (from the origin for the first),
  /// then a sensory frame holding the scan. What rbpf-slam and pf-localization's particle
  /// filters consume directly.
  ActionsSensoryFrames = 1,
};

/// \brief "observations" or "actions".
std::string toString(RawlogFormat format);
/// \brief Parses "observations" or "actions"; throws InvalidArgument naming the value.
RawlogFormat rawlogFormatFromString(const std::string& name);

/// \brief Options of writeRawlogScans and writeSimplemap.
struct RawlogWriteOptions {
  std::string sensorLabel = "LASER";  ///< sensorLabel of every CObservation2DRangeScan
  int compression = 1;                ///< gzip level 0 (none) .. 9 (smallest)
  double angleTolerance = 1e-5;       ///< allowed deviation from evenly spaced beams (rad)
  RawlogFormat format = RawlogFormat::ObservationsOnly;  ///< rawlogs only: the layout
  /// ActionsSensoryFrames: the odometry uncertainty each CActionRobotMovement2D carries (MRPT's
  /// motion model, CActionRobotMovement2D::computeFromOdometry); MRPT's defaults.
  mrpt::obs::CActionRobotMovement2D::TMotionModelOptions motionModel;
};

/// \brief Writes `scans` as a rawlog in options.format, every entry with the scan's timestamp,
/// gzip-compressed. The robot pose of a scan is its sensor pose (x, y, theta) and the MRPT scan's
/// sensorPose a pure yaw (toMrptScan), so readRawlogScans gives the scans back. Written
/// atomically (sfgmp::io::AtomicFileWriter: temporary file in the same folder, fsync, rename).
/// Throws InvalidArgument naming the scan for scans MRPT cannot represent (uneven beam spacing,
/// NaN), std::runtime_error naming the path on I/O failure.
void writeRawlogScans(const std::vector<LaserScan>& scans, const std::string& path,
                      const RawlogWriteOptions& options = {});

/// \brief Writes `scans` as an mrpt::maps::CSimpleMap (what observations2map, pf-localization and
/// the map builders read): one keyframe per scan, a CPose3DPDFGaussian at the robot pose (zero
/// covariance: the poses are the log's corrected ones) and a sensory frame holding the
/// CObservation2DRangeScan with the log's beam count, aperture, beam order, ranges (no-return
/// beams flagged invalid) and timestamp. gzip-compressed, written atomically; errors as
/// writeRawlogScans. (options.format and options.motionModel do not apply.)
void writeSimplemap(const std::vector<LaserScan>& scans, const std::string& path,
                    const RawlogWriteOptions& options = {});

/// \brief The 2D laser scans of a CSimpleMap file (gzip-compressed or plain), in keyframe order,
/// each seen from the world (the keyframe's mean pose composed with the scan's sensorPose).
/// Scans that are not horizontal (ScanImportOptions) are skipped; keyframes without a pose are
/// an error. A missing, truncated or corrupt file throws std::runtime_error naming it.
std::vector<LaserScan> readSimplemapScans(const std::string& path,
                                          const ScanImportOptions& options = {});

}  // namespace sfgmp::mrpt
