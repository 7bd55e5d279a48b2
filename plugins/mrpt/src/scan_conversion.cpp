/// \file scan_conversion.cpp
/// \brief sfgmp::LaserScan <-> CObservation2DRangeScan.

#include "sfgmp/mrpt/scan_conversion.hpp"

#include <mrpt/core/Clock.h>
#include <mrpt/math/CMatrixFixed.h>
#include <mrpt/math/wrap2pi.h>

#include <cmath>
#include <cstring>
#include <string>

namespace sfgmp::mrpt {
namespace {

bool finitePose(const mrpt::poses::CPose3D& p) {
  return std::isfinite(p.x()) && std::isfinite(p.y()) && std::isfinite(p.z()) &&
         std::isfinite(p.yaw()) && std::isfinite(p.pitch()) && std::isfinite(p.roll());
}

// MRPT's CObservation2DRangeScan::getScanAngle, computed in double (MRPT uses float) and
// defined for a single beam (MRPT divides by N - 1 = 0 there).
double beamAngle(const mrpt::obs::CObservation2DRangeScan& scan, bool rightToLeft, size_t i) {
  const size_t n = scan.getScanSize();
  if (n <= 1) return 0.0;
  const double aperture = scan.aperture;
  const double step = aperture / static_cast<double>(n - 1);
  return rightToLeft ? -0.5 * aperture + step * static_cast<double>(i)
                     : 0.5 * aperture - step * static_cast<double>(i);
}

}  // namespace

bool scanRightToLeft(const mrpt::obs::CObservation2DRangeScan& scan) {
  static_assert(sizeof(bool) == 1, "a bool is one byte");
  unsigned char byte = 0;
  std::memcpy(&byte, &scan.rightToLeft, 1);
  if (byte > 1)
    throw InvalidArgument("MRPT scan: its rightToLeft flag holds byte " + std::to_string(byte) +
                          ", neither 0 nor 1 (a corrupt archive)");
  return byte == 1;
}

bool fromMrptScan(const mrpt::obs::CObservation2DRangeScan& scan,
                  const mrpt::poses::CPose3D& robotPose, LaserScan& out,
                  const ScanImportOptions& options) {
  const mrpt::poses::CPose3D sensor = robotPose + scan.sensorPose;
  if (!finitePose(sensor))
    throw InvalidArgument("MRPT scan: non-finite sensor pose " + sensor.asString());
  const auto& rot = sensor.getRotationMatrix();
  const double zz = rot(2, 2);  // cosine between the sensor's z axis and the world's
  const double cosTol = std::cos(options.horizontalTolerance);
  const bool upright = zz >= cosTol;
  if (!upright && zz > -cosTol) return false;  // tilted: not a planar scan of the floor plan

  const bool rightToLeft = scanRightToLeft(scan);
  const size_t n = scan.getScanSize();
  LaserScan s;
  s.x = sensor.x();
  s.y = sensor.y();
  s.theta = sensor.yaw();
  s.maxRange = scan.maxRange;
  s.timestamp = ::mrpt::Clock::toDouble(scan.timestamp);
  s.angles.resize(n);
  s.ranges.resize(n);
  for (size_t i = 0; i < n; ++i) {
    const double a = beamAngle(scan, rightToLeft, i);
    if (upright) {
      s.angles[i] = a;
    } else {
      // Upside down: the beam direction R (cos a, sin a, 0) lies in the horizontal plane but
      // turns the other way; measure its heading from the sensor's yaw.
      const double dx = rot(0, 0) * std::cos(a) + rot(0, 1) * std::sin(a);
      const double dy = rot(1, 0) * std::cos(a) + rot(1, 1) * std::sin(a);
      s.angles[i] = ::mrpt::math::wrapToPi(std::atan2(dy, dx) - s.theta);
    }
    const double r = scan.getScanRange(i);
    s.ranges[i] = (scan.getScanRangeValidity(i) && std::isfinite(r)) ? r : s.maxRange;
  }
  out = std::move(s);
  return true;
}

void toMrptScan(const LaserScan& scan, mrpt::obs::CObservation2DRangeScan& out,
                mrpt::poses::CPose2D& robotPose, double angleTolerance, const char* what) {
  const std::string name(what);
  const size_t n = scan.angles.size();
  if (scan.ranges.size() != n)
    throw InvalidArgument(name + ": " + std::to_string(n) + " angles but " +
                          std::to_string(scan.ranges.size()) + " ranges");
  if (!std::isfinite(scan.x) || !std::isfinite(scan.y) || !std::isfinite(scan.theta))
    throw InvalidArgument(name + ": non-finite pose");
  if (!(scan.maxRange > 0) || !std::isfinite(scan.maxRange))
    throw InvalidArgument(name + ": maxRange must be finite and > 0, got " +
                          std::to_string(scan.maxRange));
  double first = 0, step = 0;
  if (n > 0) {
    first = scan.angles.front();
    if (n > 1) step = (scan.angles.back() - first) / static_cast<double>(n - 1);
    if (n > 1 && step == 0)
      throw InvalidArgument(name + ": all " + std::to_string(n) + " beams have the same angle");
    for (size_t i = 0; i < n; ++i) {
      const double a = scan.angles[i];
      if (!std::isfinite(a))
        throw InvalidArgument(name + ": angle of beam " + std::to_string(i) + " is not finite");
      if (std::abs(a - (first + step * static_cast<double>(i))) > angleTolerance)
        throw InvalidArgument(name + ": beam angles are not evenly spaced (beam " +
                              std::to_string(i) + " at " + std::to_string(a) +
                              " rad); MRPT scans need a uniform angular step");
      const double r = scan.ranges[i];
      if (std::isnan(r) || r < 0)
        throw InvalidArgument(name + ": range of beam " + std::to_string(i) + " is " +
                              std::to_string(r));
    }
  }
  const double mid = n > 1 ? first + 0.5 * step * static_cast<double>(n - 1) : first;

  out.resizeScan(n);
  out.aperture = static_cast<float>(std::abs(step) * static_cast<double>(n > 1 ? n - 1 : 0));
  out.rightToLeft = step >= 0;
  out.maxRange = static_cast<float>(scan.maxRange);
  out.sensorPose = mrpt::poses::CPose3D(0, 0, 0, mid, 0, 0);
  out.timestamp = ::mrpt::Clock::fromDouble(scan.timestamp);
  for (size_t i = 0; i < n; ++i) {
    const double r = scan.ranges[i];
    const bool valid = r < scan.maxRange;
    out.setScanRange(i, static_cast<float>(valid ? r : scan.maxRange));
    out.setScanRangeValidity(i, valid);
  }
  robotPose = mrpt::poses::CPose2D(scan.x, scan.y, scan.theta);
}

}  // namespace sfgmp::mrpt
