/// \file CHilbertMap_insert.cpp
/// \brief sfgmp::mrpt::CHilbertMap::insertObservation: a 2D range scan trains the map.

#include "sfgmp/mrpt/CHilbertMap.h"
#include "sfgmp/mrpt/scan_conversion.hpp"

#include <mrpt/obs/CObservation2DRangeScan.h>
#include <mrpt/poses/CPose3D.h>

#include <vector>

namespace sfgmp::mrpt {

bool CHilbertMap::internal_insertObservation(
    const mrpt::obs::CObservation& obs,
    const std::optional<const mrpt::poses::CPose3D>& robotPose) {
  const auto* scan = dynamic_cast<const mrpt::obs::CObservation2DRangeScan*>(&obs);
  if (scan == nullptr) return false;
  insertionOptions.validate();
  ScanImportOptions importOptions;
  importOptions.horizontalTolerance = insertionOptions.horizontalTolerance;
  LaserScan laser;
  if (!fromMrptScan(*scan, robotPose ? *robotPose : mrpt::poses::CPose3D(), laser, importOptions))
    return false;
  const LabelledPoints<2> points =
      scansToPoints(std::vector<LaserScan>{laser}, insertionOptions.sampling(insertedScans_));
  if (points.size() == 0) return false;
  if (insertionOptions.passes == 1)
    map_.partialFit(points);
  else
    map_.train(points, insertionOptions.passes);
  ++insertedScans_;
  mapChanged();
  return true;
}

}  // namespace sfgmp::mrpt
