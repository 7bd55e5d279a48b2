/// \file CHilbertMap_likelihood.cpp
/// \brief sfgmp::mrpt::CHilbertMap::computeObservationLikelihood.

#include "sfgmp/mrpt/CHilbertMap.h"
#include "sfgmp/mrpt/scan_conversion.hpp"

#include <mrpt/obs/CObservation2DRangeScan.h>
#include <mrpt/poses/CPose3D.h>

#include <algorithm>
#include <cmath>

namespace sfgmp::mrpt {

bool CHilbertMap::internal_canComputeObservationLikelihood(
    const mrpt::obs::CObservation& obs) const {
  return dynamic_cast<const mrpt::obs::CObservation2DRangeScan*>(&obs) != nullptr;
}

double CHilbertMap::internal_computeObservationLikelihood(
    const mrpt::obs::CObservation& obs, const mrpt::poses::CPose3D& takenFrom) const {
  const auto* scan = dynamic_cast<const mrpt::obs::CObservation2DRangeScan*>(&obs);
  if (scan == nullptr) return 0.0;
  likelihoodOptions.validate();
  ScanImportOptions importOptions;
  importOptions.horizontalTolerance = insertionOptions.horizontalTolerance;
  LaserScan laser;
  if (!fromMrptScan(*scan, takenFrom, laser, importOptions)) return 0.0;
  double logLikelihood = 0;
  const size_t step = static_cast<size_t>(likelihoodOptions.decimation);
  for (size_t i = 0; i < laser.ranges.size(); i += step) {
    const double r = laser.ranges[i];
    if (!(r < laser.maxRange) || r > likelihoodOptions.rangeLimit) continue;
    const double a = laser.theta + laser.angles[i];
    const Vec<2> hit(laser.x + r * std::cos(a), laser.y + r * std::sin(a));
    logLikelihood +=
        std::log(std::max(map_.occupancy(hit), likelihoodOptions.probabilityFloor));
  }
  return logLikelihood;
}

}  // namespace sfgmp::mrpt
