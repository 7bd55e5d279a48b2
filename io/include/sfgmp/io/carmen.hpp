#pragma once
/// \file carmen.hpp
/// \brief A reader for CARMEN laser logs (`FLASER`, `ROBOTLASER1`, `PARAM`), independent of
/// MRPT's parser (whose timestamps and default aperture are wrong for logs like Intel-Lab's).
///
/// One message per line, fields separated by white space (CARMEN's logger, `writelog.c`):
///
///     FLASER n r_0 ... r_{n-1} x y theta odom_x odom_y odom_theta ipc_timestamp host
///     logger_timestamp ROBOTLASER1 laser_type start_angle fov angular_res max_range accuracy
///     remission_mode
///                 n r_0 ... r_{n-1} m rem_0 ... rem_{m-1} laser_x laser_y laser_theta
///                 robot_x robot_y robot_theta tv rv forward_safety side_safety turn_axis
///                 ipc_timestamp host logger_timestamp
///     PARAM name value [ipc_time host logger_timestamp]
///
/// Geometry:
///  - FLASER: `x y theta` is the laser pose. Beam i (0-based) points at
///    theta + start + i * step, where the field of view F is CarmenOptions::fovDegrees, else the
///    log's `PARAM laser_front_laser_fov`, else 180 degrees; step is
///    CarmenOptions::resolutionDegrees, else `PARAM laser_front_laser_resolution`, else F / n;
///    start = -F / 2, except that when only a resolution is known, F = n * step.
///    With no PARAM (Intel-Lab: n = 180) beam i points at theta - 90 deg + i * 180 deg / n =
///    theta + (i - 90) deg.
///  - ROBOTLASER1: the laser pose (not the robot pose); beam i at
///    laser_theta + start_angle + i * angular_res (radians, as CARMEN writes them).
/// No return: a range r >= LaserScan::maxRange is "no return". maxRange is
/// CarmenOptions::maxRange when > 0, else the message's own max_range (ROBOTLASER1) or
/// `PARAM robot_front_laser_max` (FLASER), else CarmenOptions::defaultMaxRange (80 m). Intel-Lab
/// has no PARAM lines and writes 81.83 for "no return" (its largest real return is 25.4 m), so
/// the 80 m default classifies its beams correctly.
/// Time: LaserScan::timestamp is the message's own (ipc) timestamp, in seconds.
///
/// A PARAM applies to the laser messages after it. `ODOM`, `NEFF`, `TRUEPOS`, `RAWLASER*`,
/// `RLASER`, `SYNC` and other message types, comments (`#`) and blank lines are skipped.
/// A malformed line (wrong number of fields, a field that is not a finite number, a negative
/// range, a last line cut off without its end of line) throws std::runtime_error
/// "FILE:LINE: what is wrong"; with CarmenOptions::lenient it is skipped and counted instead.

#include "sfgmp/dataset.hpp"
#include "sfgmp/option_table.hpp"

#include <cstddef>
#include <iosfwd>
#include <map>
#include <string>
#include <vector>

namespace sfgmp::io {

/// \brief How a CARMEN log is read (see the file comment for the geometry rules; fields:
/// OptionTable<io::CarmenOptions>).
struct CarmenOptions {
  bool lenient = false;
  double defaultMaxRange = 80.0;
  double maxRange = 0.0;
  double fovDegrees = 0.0;
  double resolutionDegrees = 0.0;
  bool robotLaser = true;
  std::size_t maxWarnings = 50;

  /// \brief Throws InvalidArgument naming the first option out of range.
  void validate() const;
};

}  // namespace sfgmp::io

namespace sfgmp {

/// \brief The fields of io::CarmenOptions.
template <>
struct OptionTable<io::CarmenOptions> {
  static constexpr const char* name = "CarmenOptions";
  template <class V>
  static void visit(V&& v) {
    using O = io::CarmenOptions;
    v(field("lenient", &O::lenient, "", "skip and count malformed lines instead of throwing"));
    v(field("defaultMaxRange", &O::defaultMaxRange, "m",
            "max range when neither the message nor a PARAM gives it")
          .positive());
    v(field("maxRange", &O::maxRange, "m", "when > 0, overrides every max range of the log")
          .nonNegative());
    v(field("fovDegrees", &O::fovDegrees, "deg",
            "FLASER: when > 0, overrides the field of view")
          .inRange(0, 360));
    v(field("resolutionDegrees", &O::resolutionDegrees, "deg",
            "FLASER: when > 0, overrides the beam spacing")
          .inRange(0, 360));
    v(field("robotLaser", &O::robotLaser, "", "read ROBOTLASER1 messages (else skip them)"));
    v(field("maxWarnings", &O::maxWarnings, "",
            "warnings kept in CarmenLog::warnings (the rest counted)"));
  }
};

}  // namespace sfgmp

namespace sfgmp::io {

inline void CarmenOptions::validate() const { validateFields(*this); }

/// \brief The scans of a CARMEN log and what was skipped.
struct CarmenLog {
  std::vector<LaserScan> scans;               ///< FLASER / ROBOTLASER1 scans, in log order
  std::vector<long> scanLines;                ///< 1-based line number of each scan
  long skippedLines = 0;                      ///< blank, comment and ignored-message lines
  long malformedLines = 0;                    ///< malformed lines skipped (lenient mode only)
  std::vector<std::string> warnings;          ///< notes on what was skipped or assumed
  std::map<std::string, std::string> params;  ///< last value of every PARAM seen
};

/// \brief Reads the CARMEN log at `path`; throws std::runtime_error naming the file (and line).
CarmenLog readCarmenLog(const std::string& path, const CarmenOptions& options = {});

/// \brief Reads a CARMEN log from `in`; `name` stands for the file in messages.
CarmenLog readCarmenLog(std::istream& in, const std::string& name,
                        const CarmenOptions& options = {});

}  // namespace sfgmp::io
