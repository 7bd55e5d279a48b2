/// \file CHilbertMap_matching.cpp
/// \brief sfgmp::mrpt::CHilbertMap as points for scan matchers: the occupied boundary
/// (getAsSimplePointsMap), and the matching functions of that points map.

#include "config_fields.hpp"
#include "sfgmp/mrpt/CHilbertMap.h"

#include <mrpt/maps/CPointsMap.h>
#include <mrpt/poses/CPose2D.h>
#include <mrpt/poses/CPose3D.h>

#include <algorithm>
#include <memory>

namespace sfgmp::mrpt {
const mrpt::maps::CSimplePointsMap& CHilbertMap::boundaryPoints(bool for3d) const {
  std::lock_guard<std::mutex> lock(derived_.mutex);
  const BoundaryOptions& o = likelihoodOptions.boundary;
  if (!derived_.boundary || !detail::sameFields(derived_.boundaryOptions, o)) {
    const PointSet<2> points = occupiedBoundary(map_, o);
    auto cloud = std::make_shared<mrpt::maps::CSimplePointsMap>();
    cloud->reserve(static_cast<size_t>(points.rows()));
    for (Eigen::Index i = 0; i < points.rows(); ++i)
      cloud->insertPointFast(static_cast<float>(points(i, 0)), static_cast<float>(points(i, 1)),
                             0.0f);
    cloud->mark_as_modified();  // rebuilds the k-d tree on the next query
    derived_.boundary3d = std::make_shared<mrpt::maps::CSimplePointsMap>(*cloud);
    derived_.boundary = std::move(cloud);
    derived_.boundaryOptions = o;
  }
  return for3d ? *derived_.boundary3d : *derived_.boundary;
}

const mrpt::maps::CSimplePointsMap* CHilbertMap::getAsSimplePointsMap() const {
  return &boundaryPoints();
}

void CHilbertMap::determineMatching2D(const mrpt::maps::CMetricMap* otherMap,
                                      const mrpt::poses::CPose2D& otherMapPose,
                                      mrpt::tfest::TMatchingPairList& correspondences,
                                      const mrpt::maps::TMatchingParams& params,
                                      mrpt::maps::TMatchingExtraResults& extraResults) const {
  // MRPT's points maps match points maps only; another map that offers its points (a Hilbert
  // map's boundary, a multi-map's points map) is matched through them, anything else has none.
  const mrpt::maps::CMetricMap* points = otherMap;
  if (otherMap != nullptr && dynamic_cast<const mrpt::maps::CPointsMap*>(otherMap) == nullptr)
    points = otherMap->getAsSimplePointsMap();
  if (points == nullptr) {
    correspondences.clear();
    extraResults = mrpt::maps::TMatchingExtraResults();
    return;
  }
  boundaryPoints().determineMatching2D(points, otherMapPose, correspondences, params,
                                       extraResults);
}

float CHilbertMap::compute3DMatchingRatio(const mrpt::maps::CMetricMap* otherMap,
                                          const mrpt::poses::CPose3D& otherMapPose,
                                          const mrpt::maps::TMatchingRatioParams& params) const {
  const mrpt::maps::CMetricMap* points = otherMap;
  if (otherMap != nullptr && dynamic_cast<const mrpt::maps::CPointsMap*>(otherMap) == nullptr)
    points = otherMap->getAsSimplePointsMap();
  if (points == nullptr) return 0.0f;
  return boundaryPoints(true).compute3DMatchingRatio(points, otherMapPose, params);
}

float CHilbertMap::squareDistanceToClosestCorrespondence(float x0, float y0) const {
  likelihoodOptions.validate();
  const float cap = static_cast<float>(likelihoodOptions.searchRadius * likelihoodOptions.searchRadius);
  const auto& points = boundaryPoints();
  if (points.empty()) return cap;
  return std::min(points.squareDistanceToClosestCorrespondence(x0, y0), cap);
}

}  // namespace sfgmp::mrpt
