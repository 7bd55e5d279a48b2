/// \file CHilbertMap_matching.cpp
/// \brief sfgmp::mrpt::CHilbertMap: correspondences with points maps (determineMatching2D and
/// friends), for scan matchers such as ICP.

#include "sfgmp/mrpt/CHilbertMap.h"

#include <mrpt/maps/CPointsMap.h>
#include <mrpt/poses/CPose2D.h>
#include <mrpt/poses/CPose3D.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

namespace sfgmp::mrpt {

bool CHilbertMap::nearestOccupied(double x, double y, double radius, double& ox, double& oy,
                                  std::uint32_t& cell) const {
  const double h = likelihoodOptions.searchStep > 0 ? likelihoodOptions.searchStep
                                                    : 0.5 * map_.resolution();
  const int k = static_cast<int>(std::ceil(radius / h));
  const int side = 2 * k + 1;
  const double r2 = radius * radius;
  double best = std::numeric_limits<double>::infinity();
  // Rings of growing Chebyshev radius: ring m is at least m h away, so the search stops once
  // the best hit is closer than that.
  for (int m = 0; m <= k; ++m) {
    if (best <= (m * h) * (m * h)) break;
    for (int j = -m; j <= m; ++j) {
      for (int i = -m; i <= m; ++i) {
        if (std::max(std::abs(i), std::abs(j)) != m) continue;
        const double d2 = (i * h) * (i * h) + (j * h) * (j * h);
        if (d2 > r2 || d2 >= best) continue;
        const Vec<2> q(x + i * h, y + j * h);
        if (map_.occupancy(q) > likelihoodOptions.occupiedThreshold) {
          best = d2;
          ox = q.x();
          oy = q.y();
          cell = static_cast<std::uint32_t>((j + k) * side + (i + k));
        }
      }
    }
  }
  return std::isfinite(best);
}

void CHilbertMap::determineMatching2D(const mrpt::maps::CMetricMap* otherMap,
                                      const mrpt::poses::CPose2D& otherMapPose,
                                      mrpt::tfest::TMatchingPairList& correspondences,
                                      const mrpt::maps::TMatchingParams& params,
                                      mrpt::maps::TMatchingExtraResults& extraResults) const {
  correspondences.clear();
  extraResults = mrpt::maps::TMatchingExtraResults();
  likelihoodOptions.validate();
  const auto* points = dynamic_cast<const mrpt::maps::CPointsMap*>(otherMap);
  if (points == nullptr) return;
  const size_t step = std::max<size_t>(1, params.decimation_other_map_points);
  size_t considered = 0;
  double sumSquares = 0;
  for (size_t j = params.offset_other_map_points; j < points->size(); j += step) {
    float lx = 0, ly = 0, lz = 0;
    points->getPoint(j, lx, ly, lz);
    double gx = 0, gy = 0;
    otherMapPose.composePoint(lx, ly, gx, gy);
    ++considered;
    const double pivot = std::hypot(gx - params.angularDistPivotPoint.x,
                                    gy - params.angularDistPivotPoint.y);
    const double radius =
        params.maxDistForCorrespondence + params.maxAngularDistForCorrespondence * pivot;
    if (!(radius > 0)) continue;
    double ox = 0, oy = 0;
    std::uint32_t cell = 0;
    if (!nearestOccupied(gx, gy, radius, ox, oy, cell)) continue;
    mrpt::tfest::TMatchingPair pair(cell, static_cast<std::uint32_t>(j), static_cast<float>(ox),
                                    static_cast<float>(oy), 0.0f, lx, ly, lz);
    const double d2 = (ox - gx) * (ox - gx) + (oy - gy) * (oy - gy);
    pair.errorSquareAfterTransformation = static_cast<float>(d2);
    sumSquares += d2;
    correspondences.push_back(pair);
  }
  extraResults.sumSqrDist = static_cast<float>(sumSquares);
  extraResults.correspondencesRatio =
      considered > 0 ? static_cast<float>(correspondences.size()) / considered : 0.0f;
}

float CHilbertMap::compute3DMatchingRatio(const mrpt::maps::CMetricMap*,
                                          const mrpt::poses::CPose3D&,
                                          const mrpt::maps::TMatchingRatioParams&) const {
  return 0.0f;
}

float CHilbertMap::squareDistanceToClosestCorrespondence(float x0, float y0) const {
  likelihoodOptions.validate();
  const double r = likelihoodOptions.searchRadius;
  double ox = 0, oy = 0;
  std::uint32_t cell = 0;
  if (!nearestOccupied(x0, y0, r, ox, oy, cell)) return static_cast<float>(r * r);
  return static_cast<float>((ox - x0) * (ox - x0) + (oy - y0) * (oy - y0));
}

}  // namespace sfgmp::mrpt
