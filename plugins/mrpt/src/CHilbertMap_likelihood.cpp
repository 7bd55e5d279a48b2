/// \file CHilbertMap_likelihood.cpp
/// \brief sfgmp::mrpt::CHilbertMap::computeObservationLikelihood: sfgmp::ScanLikelihoodModel on
/// the map, the model kept while the map and its options stay the same, and the last
/// observation's beams kept while it is evaluated at many poses (a particle filter's update).

#include "config_fields.hpp"
#include "sfgmp/mrpt/CHilbertMap.h"
#include "sfgmp/mrpt/scan_conversion.hpp"

#include <mrpt/core/Clock.h>
#include <mrpt/obs/CObservation2DRangeScan.h>
#include <mrpt/poses/CPose3D.h>

#include <cmath>
#include <cstdint>
#include <cstring>

namespace sfgmp::mrpt {
namespace {

// A hash (FNV-1a over 64-bit words) of the object's address, its ranges, geometry and timestamp:
// a particle filter's many calls with one observation prepare its beams once. As for MRPT's own
// per-observation caches (buildAuxPointsMap), an observation changed in place is seen as new
// when its ranges, geometry or timestamp change; its validity flags alone are not looked at
// (reading them costs an out-of-line call per beam, more than the likelihood itself).
std::uint64_t scanKey(const ::mrpt::obs::CObservation2DRangeScan& scan, double tolerance) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  const auto mix = [&h](std::uint64_t w) { h = (h ^ w) * 0x100000001b3ULL; };
  const auto mixDouble = [&mix](double v) {
    std::uint64_t w;
    std::memcpy(&w, &v, sizeof w);
    mix(w);
  };
  mix(reinterpret_cast<std::uintptr_t>(&scan));
  const std::size_t n = scan.getScanSize();
  mix(n);
  if (n > 0) {  // the ranges are contiguous floats
    const float* r = &scan.getScanRange(0);
    std::size_t i = 0;
    for (; i + 2 <= n; i += 2) {
      std::uint64_t w;
      std::memcpy(&w, r + i, sizeof w);
      mix(w);
    }
    if (i < n) mixDouble(r[i]);
  }
  mixDouble(scan.aperture);
  unsigned char rightToLeft = 0;  // its byte: a corrupt archive can leave neither 0 nor 1 there
  std::memcpy(&rightToLeft, &scan.rightToLeft, 1);
  mix(rightToLeft);
  mixDouble(scan.maxRange);
  for (int k = 0; k < 6; ++k) mixDouble(scan.sensorPose[k]);
  mixDouble(::mrpt::Clock::toDouble(scan.timestamp));
  mixDouble(tolerance);
  return h;
}

}  // namespace


std::shared_ptr<const ScanLikelihoodModel> CHilbertMap::likelihoodModel() const {
  std::lock_guard<std::mutex> lock(derived_.mutex);
  return modelLocked();
}

std::shared_ptr<const ScanLikelihoodModel> CHilbertMap::modelLocked() const {
  // Built for the current map and options; options changed since (they are public) rebuild it,
  // and the prepared beams (which depend on decimation and rangeLimit) with it.
  if (!derived_.model || !detail::sameFields(derived_.model->options(), likelihoodOptions.model())) {
    likelihoodOptions.validate();
    derived_.model = std::make_shared<const ScanLikelihoodModel>(map_, likelihoodOptions.model());
    derived_.scan.reset();
  }
  return derived_.model;
}

bool CHilbertMap::internal_canComputeObservationLikelihood(
    const mrpt::obs::CObservation& obs) const {
  return dynamic_cast<const mrpt::obs::CObservation2DRangeScan*>(&obs) != nullptr;
}

double CHilbertMap::internal_computeObservationLikelihood(
    const mrpt::obs::CObservation& obs, const mrpt::poses::CPose3D& takenFrom) const {
  const auto* scan = dynamic_cast<const mrpt::obs::CObservation2DRangeScan*>(&obs);
  if (scan == nullptr) return 0.0;
  ScanImportOptions importOptions;
  importOptions.horizontalTolerance = insertionOptions.horizontalTolerance;
  const bool planar = std::abs(takenFrom.pitch()) < 1e-12 && std::abs(takenFrom.roll()) < 1e-12;
  if (!planar) {  // rare: the beams depend on the full 3D pose; nothing to reuse
    LaserScan laser;
    if (!fromMrptScan(*scan, takenFrom, laser, importOptions)) return 0.0;
    return likelihoodModel()->logLikelihood(laser);
  }
  // The beams in the robot's frame, once per observation.
  const std::uint64_t key = scanKey(*scan, importOptions.horizontalTolerance);
  std::shared_ptr<const ScanLikelihoodModel> model;
  std::shared_ptr<const PreparedScan> beams;
  {
    std::lock_guard<std::mutex> lock(derived_.mutex);
    model = modelLocked();
    if (derived_.scan && derived_.scanKey == key) beams = derived_.scan;
  }
  if (!beams) {
    LaserScan laser;
    if (!fromMrptScan(*scan, mrpt::poses::CPose3D(), laser, importOptions)) return 0.0;
    beams = std::make_shared<const PreparedScan>(model->prepare(laser));
    std::lock_guard<std::mutex> lock(derived_.mutex);
    derived_.scan = beams;
    derived_.scanKey = key;
  }
  return model->logLikelihood(*beams, Vec<3>(takenFrom.x(), takenFrom.y(), takenFrom.yaw()));
}


}  // namespace sfgmp::mrpt
