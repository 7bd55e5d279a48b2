#pragma once
/// \file scan_conversion.hpp
/// \brief sfgmp::LaserScan <-> mrpt::obs::CObservation2DRangeScan, with MRPT's beam geometry.

#include "sfgmp/dataset.hpp"
#include "sfgmp/mrpt/mrpt_namespace.hpp"
#include "sfgmp/option_table.hpp"

#include <mrpt/obs/CObservation2DRangeScan.h>
#include <mrpt/poses/CPose2D.h>
#include <mrpt/poses/CPose3D.h>

namespace sfgmp::mrpt {

/// \brief How MRPT scans are read into sfgmp::LaserScan (fromMrptScan; fields:
/// OptionTable<mrpt::ScanImportOptions>).
struct ScanImportOptions {
  double horizontalTolerance = 0.01;

  /// \brief Throws InvalidArgument naming the first option out of range.
  void validate() const;
};

}  // namespace sfgmp::mrpt

namespace sfgmp {

/// \brief The fields of mrpt::ScanImportOptions.
template <>
struct OptionTable<mrpt::ScanImportOptions> {
  static constexpr const char* name = "ScanImportOptions";
  template <class V>
  static void visit(V&& v) {
    using O = mrpt::ScanImportOptions;
    v(field("horizontalTolerance", &O::horizontalTolerance, "rad",
            "a scan is used only when the sensor's z axis is within this angle of the world's "
            "(or of its opposite, for a sensor mounted upside down); same role as MRPT's "
            "COccupancyGridMap2D insertion option horizontalTolerance, more lenient by default")
          .nonNegative());
  }
};

}  // namespace sfgmp

namespace sfgmp::mrpt {

inline void ScanImportOptions::validate() const { validateFields(*this); }

/// \brief The scan seen from the world: `robotPose` composed with `scan.sensorPose`.
///
/// Beam i points at MRPT's getScanAngle(i) in the sensor frame (aperture spread evenly over
/// N - 1 gaps, counter-clockwise when rightToLeft), projected into the horizontal plane (a sensor
/// mounted upside down mirrors the angles). A range flagged invalid by getScanRangeValidity(i)
/// (no echo) becomes maxRange, i.e. a no-return beam for scansToPoints. The timestamp is
/// mrpt::Clock::toDouble (s). Returns false (leaving `out` untouched) when the sensor is not
/// horizontal within the tolerance; throws InvalidArgument on a non-finite pose, or a
/// rightToLeft flag holding neither 0 nor 1 (scanRightToLeft).
bool fromMrptScan(const mrpt::obs::CObservation2DRangeScan& scan,
                  const mrpt::poses::CPose3D& robotPose, LaserScan& out,
                  const ScanImportOptions& options = {});

/// \brief `scan.rightToLeft`, read as the byte that is stored there. MRPT's deserialisation copies
/// the file's byte into the bool, so a corrupt archive leaves e.g. 254 in it, and loading a bool
/// that holds neither 0 nor 1 is undefined behaviour. Throws InvalidArgument (naming the byte)
/// for such a byte.
bool scanRightToLeft(const mrpt::obs::CObservation2DRangeScan& scan);

/// \brief An MRPT scan equivalent to `scan`, and the robot pose to insert it at.
///
/// The robot pose is the LaserScan's sensor pose (x, y, theta); the scan's sensorPose is a pure
/// yaw by the mean beam angle, so that MRPT's symmetric beam layout (getScanAngle) reproduces
/// the LaserScan's angles: aperture = |a_{N-1} - a_0|, rightToLeft when angles increase.
/// Beams with range >= maxRange (no return) are stored as maxRange and flagged invalid.
/// Throws InvalidArgument (naming `what` and the beam) when the angles are not evenly spaced
/// within `angleTolerance` (rad), sizes differ, or a range or the pose is NaN or negative.
void toMrptScan(const LaserScan& scan, mrpt::obs::CObservation2DRangeScan& out,
                mrpt::poses::CPose2D& robotPose, double angleTolerance = 1e-5,
                const char* what = "laser scan");

}  // namespace sfgmp::mrpt
