/// \file CHilbertMap_common.cpp
/// \brief sfgmp::mrpt::CHilbertMap: registration with MRPT, construction, clearing, description.

#include "CHilbertMap_internal.hpp"
#include "sfgmp/mrpt/CHilbertMap.h"

#include <mrpt/rtti/CObject.h>

#include <memory>
#include <sstream>
#include <string>
#include <utility>

// Registration: .ini creation by both names, and RTTI for deserialisation.
IMPLEMENTS_SERIALIZABLE(CHilbertMap, CMetricMap, sfgmp::mrpt)
MAP_DEFINITION_REGISTER("sfgmp::mrpt::CHilbertMap,hilbertMap", sfgmp::mrpt::CHilbertMap)

// RTTI registration, as a dynamic initialiser placed after IMPLEMENTS_SERIALIZABLE's: C++ runs a
// file's dynamic initialisers in order, so the class id (a std::function inside, hence dynamically
// initialised) is complete when it is registered. MRPT_INITIALIZER (an
// __attribute__((constructor)) function) has no such order: clang runs it first, and the class
// was registered with no name, so no archive holding a CHilbertMap could be read back.
namespace {
const bool sfgmp_mrpt_classes_registered = [] {
  ::mrpt::rtti::registerClass(CLASS_ID(sfgmp::mrpt::CHilbertMap));
  return true;
}();
}  // namespace

namespace sfgmp::mrpt {

HilbertMap<2> detail::makeEmptyMap(const HilbertMapOptions& options, const Box<2>& extent) {
  options.validate();
  if (!extent.lo.allFinite() || !extent.hi.allFinite() ||
      !(extent.hi.array() > extent.lo.array()).all())
    throw InvalidArgument("CHilbertMap: the extent must satisfy min_x < max_x and min_y < max_y");
  HilbertMap<2>::checkMemoryFor(options, extent);
  std::unique_ptr<FeatureMap<2>> features;
  switch (options.features) {
    case FeatureKind::Sparse:
      features = std::make_unique<SparseFeatures<2>>(extent, options.spacing, options.gamma,
                                                     options.cutoff);
      break;
    case FeatureKind::Fourier:
      features = std::make_unique<RandomFourierFeatures<2>>(options.components, options.gamma,
                                                            options.seed);
      break;
    case FeatureKind::Nystrom: {
      // No data yet: inducing points on a regular grid over the extent.
      PointSet<2> corners(2, 2);
      corners.row(0) = extent.lo.transpose();
      corners.row(1) = extent.hi.transpose();
      features = std::make_unique<NystromFeatures<2>>(
          NystromFeatures<2>::chooseCentres(corners, options.components, NystromCentres::Grid,
                                            options.seed),
          options.gamma);
      break;
    }
  }
  return HilbertMap<2>(std::move(features), options, extent);
}

CHilbertMap::CHilbertMap()
    : map_(detail::makeEmptyMap(HilbertMapOptions{}, detail::defaultExtent())) {}

CHilbertMap::CHilbertMap(const HilbertMapOptions& options, const Box<2>& extent)
    : map_(detail::makeEmptyMap(options, extent)) {}

CHilbertMap::CHilbertMap(HilbertMap<2> map) : map_(std::move(map)) {}

void CHilbertMap::setHilbertMap(HilbertMap<2> map) {
  map_ = std::move(map);
  insertedScans_ = 0;
  mapChanged();
}

double CHilbertMap::occupancy(double x, double y) const { return map_.occupancy(Vec<2>(x, y)); }

bool CHilbertMap::isEmpty() const { return map_.weights().isZero(0.0); }

void CHilbertMap::internal_clear() {
  map_ = HilbertMap<2>(map_.features().clone(), map_.options(), map_.bounds());
  insertedScans_ = 0;
  mapChanged();
}

void CHilbertMap::mapChanged() {
  std::lock_guard<std::mutex> lock(derived_.mutex);
  derived_.model.reset();
  derived_.scan.reset();
  derived_.boundary.reset();
  derived_.boundary3d.reset();
  derived_.texture.reset();
}

std::string CHilbertMap::asString() const {
  const auto& f = map_.features();
  const Box<2> b = map_.bounds();
  std::ostringstream s;
  s << "sfgmp::mrpt::CHilbertMap: " << toString(f.kind()) << " features (M = " << f.size()
    << ", gamma = " << f.gamma() << " 1/m^2, length scale " << f.lengthScale() << " m) over ["
    << b.lo.x() << ", " << b.hi.x() << "] x [" << b.lo.y() << ", " << b.hi.y() << "] m, "
    << insertedScans_ << " scans inserted, " << map_.steps() << " SGD steps, "
    << (map_.weights().array() != 0.0).count() << " non-zero weights";
  return s.str();
}

}  // namespace sfgmp::mrpt
