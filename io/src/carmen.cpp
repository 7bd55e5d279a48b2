/// \file carmen.cpp
/// \brief CARMEN log reader (FLASER, ROBOTLASER1, PARAM); see carmen.hpp for the rules.

#include "sfgmp/io/carmen.hpp"

#include "sfgmp/io/text.hpp"

#include "sfgmp/memory_budget.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <istream>
#include <optional>
#include <set>
#include <stdexcept>
#include <string_view>

namespace sfgmp::io {
namespace {

constexpr double kDegree = M_PI / 180.0;
constexpr long long kMaxBeams = 1 << 20;  // far above any laser; guards against garbage counts

/// A malformed line: the message without the "FILE:LINE: " prefix.
struct LineError {
  std::string what;
};

// Message types CARMEN (and GMapping's output) writes that carry no front-laser scan.
const std::set<std::string_view>& knownSkipped() {
  // clang-format off
  static const std::set<std::string_view> types = {
      "ODOM",            "NEFF",            "TRUEPOS",         "SYNC",
      "RAWLASER1",       "RAWLASER2",       "RAWLASER3",       "RAWLASER4",
      "ROBOTLASER2",     "RLASER",          "LASER3",          "LASER4",
      "REMISSIONFLASER", "REMISSIONRLASER", "REMISSIONLASER3", "REMISSIONLASER4",
      "NMEAGGA",         "NMEARMC",         "SONAR",           "BUMPER",
      "SCANMARK",        "POSITIONLASER",   "ODOM_ACK",        "TRUEPOS_ACK",
      "GLOBALPOS",       "GLOBALPOS_ACK",   "ROBOTVELOCITY",   "VECTORMOVE",
      "ARM",             "FLASER_ACK",      "ROBOTLASER_ACK1", "ROBOTLASER_ACK2",
      "IMU",             "GPS",             "VELOCITY",        "BASE"};
  // clang-format on
  return types;
}

bool isIdentifier(std::string_view token) {
  if (token.empty()) return false;
  for (char c : token) {
    const bool ok =
        (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_';
    if (!ok) return false;
  }
  return !(token[0] >= '0' && token[0] <= '9');
}

class Reader {
 public:
  Reader(const std::string& name, const CarmenOptions& options) : name_(name), options_(options) {
    options.validate();
  }

  CarmenLog read(std::istream& in) {
    std::string line;
    long lineNo = 0;
    while (std::getline(in, line)) {
      ++lineNo;
      const bool terminated = !in.eof();
      try {
        handleLine(line, lineNo, terminated);
      } catch (const LineError& e) {
        const std::string message = name_ + ":" + std::to_string(lineNo) + ": " + e.what;
        if (!options_.lenient) throw std::runtime_error(message);
        ++log_.malformedLines;
        warn("skipped malformed line " + message);
      }
    }
    if (in.bad())
      throw std::runtime_error(name_ + ": read error after line " + std::to_string(lineNo));
    for (const auto& [type, count] : ignoredCounts_)
      warn("ignored " + std::to_string(count) + " " + type + " line(s)");
    if (droppedWarnings_ > 0)
      log_.warnings.push_back("(" + std::to_string(droppedWarnings_) + " more warnings not shown)");
    return std::move(log_);
  }

 private:
  void warn(std::string text) {
    if (log_.warnings.size() < options_.maxWarnings)
      log_.warnings.push_back(std::move(text));
    else
      ++droppedWarnings_;
  }

  void handleLine(std::string_view line, long lineNo, bool terminated) {
    splitWhitespace(line, tokens_);
    if (tokens_.empty() || tokens_[0].front() == '#') {
      ++log_.skippedLines;
      return;
    }
    if (!terminated) throw LineError{"last line ends without an end of line (file truncated?)"};
    const std::string_view type = tokens_[0];
    if (type == "FLASER") {
      parseFlaser(lineNo);
    } else if (type == "ROBOTLASER1") {
      if (options_.robotLaser) {
        parseRobotLaser(lineNo);
      } else {
        ++log_.skippedLines;
        ++ignoredCounts_["ROBOTLASER1"];
      }
    } else if (type == "PARAM") {
      parseParam();
    } else if (isIdentifier(type)) {
      ++log_.skippedLines;
      const std::string key(type);
      if (knownSkipped().count(type) == 0 && ignoredCounts_.count(key) == 0)
        warn("unknown message type " + quoteToken(type) + " at line " + std::to_string(lineNo) +
             " skipped");
      ++ignoredCounts_[key];
    } else {
      throw LineError{"unrecognised line starting with " + quoteToken(type)};
    }
  }

  double number(std::size_t index, const char* what) const {
    double v;
    if (!parseFinite(tokens_[index], v))
      throw LineError{std::string(tokens_[0]) + ": field " + std::to_string(index) + " (" + what +
                      ") is not a finite number: " + quoteToken(tokens_[index])};
    return v;
  }

  long long count(std::size_t index, const char* what) const {
    long long n;
    if (!parseInteger(tokens_[index], n) || n < 0 || n > kMaxBeams)
      throw LineError{std::string(tokens_[0]) + ": field " + std::to_string(index) + " (" + what +
                      ") is not a valid count: " + quoteToken(tokens_[index])};
    return n;
  }

  void readRanges(std::size_t first, long long n, LaserScan& scan) const {
    scan.ranges.resize(static_cast<std::size_t>(n));
    for (long long i = 0; i < n; ++i) {
      const double r = number(first + static_cast<std::size_t>(i), "range");
      if (r < 0)
        throw LineError{
            std::string(tokens_[0]) + ": range " + std::to_string(i) +
            " is negative: " + quoteToken(tokens_[first + static_cast<std::size_t>(i)])};
      scan.ranges[static_cast<std::size_t>(i)] = r;
    }
  }

  void parseFlaser(long lineNo) {
    if (tokens_.size() < 2) throw LineError{"FLASER: the beam count is missing"};
    const long long n = count(1, "number of readings");
    const std::size_t expected = static_cast<std::size_t>(n) + 11;
    if (tokens_.size() != expected)
      throw LineError{"FLASER: expected " + std::to_string(expected) + " fields for " +
                      std::to_string(n) +
                      " readings (n r_0..r_{n-1} x y theta odom_x odom_y "
                      "odom_theta timestamp host logger_timestamp), found " +
                      std::to_string(tokens_.size())};
    LaserScan scan;
    readRanges(2, n, scan);
    const std::size_t p = 2 + static_cast<std::size_t>(n);
    scan.x = number(p, "x");
    scan.y = number(p + 1, "y");
    scan.theta = number(p + 2, "theta");
    for (std::size_t k = 3; k < 6; ++k) number(p + k, "odometry");
    scan.timestamp = number(p + 6, "timestamp");
    number(p + 8, "logger timestamp");

    // Beam geometry (carmen.hpp): overrides, then PARAM, then 180 degrees over n beams.
    const std::optional<double> fov =
        options_.fovDegrees > 0 ? std::optional<double>(options_.fovDegrees) : paramFov_;
    const std::optional<double> res = options_.resolutionDegrees > 0
                                          ? std::optional<double>(options_.resolutionDegrees)
                                          : paramResolution_;
    double startDeg, stepDeg;
    if (res) {
      stepDeg = *res;
      startDeg = fov ? -*fov / 2 : -static_cast<double>(n) * stepDeg / 2;
    } else {
      const double f = fov ? *fov : 180.0;
      stepDeg = n > 0 ? f / static_cast<double>(n) : 0.0;
      startDeg = -f / 2;
    }
    if (!geometryNoted_) {
      geometryNoted_ = true;
      if (!fov && !res)
        warn("FLASER at line " + std::to_string(lineNo) +
             ": no field of view in the log, assuming 180 degrees over " + std::to_string(n) +
             " beams");
    }
    scan.angles.resize(static_cast<std::size_t>(n));
    for (long long i = 0; i < n; ++i)
      scan.angles[static_cast<std::size_t>(i)] =
          (startDeg + static_cast<double>(i) * stepDeg) * kDegree;
    scan.maxRange = options_.maxRange > 0 ? options_.maxRange
                    : paramMaxRange_      ? *paramMaxRange_
                                          : options_.defaultMaxRange;
    push(std::move(scan), lineNo);
  }

  void parseRobotLaser(long lineNo) {
    // ROBOTLASER1 type start fov res max accuracy remission_mode n r.. m rem.. 6 pose 5 safety
    // timestamp host logger_timestamp
    if (tokens_.size() < 9) throw LineError{"ROBOTLASER1: too few fields"};
    LaserScan scan;
    number(1, "laser type");
    const double start = number(2, "start angle");
    number(3, "field of view");
    const double res = number(4, "angular resolution");
    const double maxRange = number(5, "maximum range");
    number(6, "accuracy");
    number(7, "remission mode");
    const long long n = count(8, "number of readings");
    const std::size_t remissionsAt = 9 + static_cast<std::size_t>(n);
    if (tokens_.size() <= remissionsAt)
      throw LineError{"ROBOTLASER1: expected " + std::to_string(n) +
                      " readings and a remission count, found only " +
                      std::to_string(tokens_.size()) + " fields"};
    const long long m = count(remissionsAt, "number of remissions");
    const std::size_t expected = 24 + static_cast<std::size_t>(n) + static_cast<std::size_t>(m);
    if (tokens_.size() != expected)
      throw LineError{"ROBOTLASER1: expected " + std::to_string(expected) + " fields for " +
                      std::to_string(n) + " readings and " + std::to_string(m) +
                      " remissions, found " + std::to_string(tokens_.size())};
    readRanges(9, n, scan);
    std::size_t p = remissionsAt + 1;
    for (long long i = 0; i < m; ++i) number(p++, "remission");
    scan.x = number(p, "laser x");
    scan.y = number(p + 1, "laser y");
    scan.theta = number(p + 2, "laser theta");
    for (std::size_t k = 3; k < 11; ++k) number(p + k, "robot pose / velocity / safety");
    scan.timestamp = number(p + 11, "timestamp");
    number(p + 13, "logger timestamp");
    scan.angles.resize(static_cast<std::size_t>(n));
    for (long long i = 0; i < n; ++i)
      scan.angles[static_cast<std::size_t>(i)] = start + static_cast<double>(i) * res;
    scan.maxRange = options_.maxRange > 0 ? options_.maxRange
                    : maxRange > 0        ? maxRange
                                          : options_.defaultMaxRange;
    push(std::move(scan), lineNo);
  }

  void parseParam() {
    if (tokens_.size() < 2) throw LineError{"PARAM: the parameter name is missing"};
    const std::string name(tokens_[1]);
    const std::string value = tokens_.size() >= 3 ? std::string(tokens_[2]) : std::string();
    auto positive = [&](double lo, double hi) {
      double v;
      if (!parseFinite(value, v) || !(v > lo) || v > hi)
        throw LineError{"PARAM " + name + ": value " + quoteToken(value) + " is not a number in (" +
                        std::to_string(lo) + ", " + std::to_string(hi) + "]"};
      return v;
    };
    if (name == "laser_front_laser_fov") {
      paramFov_ = positive(0, 360);
    } else if (name == "laser_front_laser_resolution") {
      paramResolution_ = positive(0, 360);
    } else if (name == "robot_front_laser_max") {
      paramMaxRange_ = positive(0, 1e6);
    }
    log_.params[name] = value;
  }

  void push(LaserScan scan, long lineNo) {
    // The scans so far (ranges and angles, and the vectors' doubling): checked at every doubling.
    scanBytes_ += sizeof(LaserScan) + sizeof(long) + 16.0 * static_cast<double>(scan.ranges.size());
    if (scanBytes_ >= nextCheck_) {
      checkMemory(2 * scanBytes_, 1,
                  name_ + ":" + std::to_string(lineNo) + ": the scans read so far");
      nextCheck_ = 2 * scanBytes_;
    }
    log_.scans.push_back(std::move(scan));
    log_.scanLines.push_back(lineNo);
  }

  const std::string& name_;
  const CarmenOptions& options_;
  CarmenLog log_;
  std::vector<std::string_view> tokens_;
  std::optional<double> paramFov_, paramResolution_, paramMaxRange_;
  std::map<std::string, long> ignoredCounts_;
  bool geometryNoted_ = false;
  double scanBytes_ = 0, nextCheck_ = 1 << 20;
  std::size_t droppedWarnings_ = 0;
};

}  // namespace

CarmenLog readCarmenLog(std::istream& in, const std::string& name, const CarmenOptions& options) {
  Reader reader(name, options);
  return reader.read(in);
}

CarmenLog readCarmenLog(const std::string& path, const CarmenOptions& options) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw std::runtime_error(
        "cannot open CARMEN log '" + path +
        "': " + (std::filesystem::exists(path, ec) ? "not a regular file" : "no such file"));
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot open CARMEN log '" + path + "'");
  return readCarmenLog(in, path, options);
}

}  // namespace sfgmp::io
