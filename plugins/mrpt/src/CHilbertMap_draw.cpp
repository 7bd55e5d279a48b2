/// \file CHilbertMap_draw.cpp
/// \brief sfgmp::mrpt::CHilbertMap in a 3D scene (getVisualizationInto).

#include "CHilbertMap_internal.hpp"
#include "sfgmp/mrpt/CHilbertMap.h"

#include <mrpt/img/CImage.h>
#include <mrpt/opengl/CSetOfObjects.h>
#include <mrpt/opengl/CTexturedPlane.h>

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace sfgmp::mrpt {

void CHilbertMap::getVisualizationInto(mrpt::opengl::CSetOfObjects& o) const {
  if (!genericMapParams.enableSaveAs3DObject) return;
  renderOptions.validate();
  const Box<2> b = map_.bounds();
  const double h = detail::effectivePixel(b, renderOptions.pixelSize, renderOptions.maxPixels);
  const int w = std::max(1, static_cast<int>(std::ceil(b.size().x() / h)));
  const int ht = std::max(1, static_cast<int>(std::ceil(b.size().y() / h)));
  std::shared_ptr<mrpt::img::CImage> texture;
  {
    std::lock_guard<std::mutex> lock(derived_.mutex);
    if (derived_.texture && derived_.texturePixel == h) texture = derived_.texture;
  }
  // The texture is computed once per map and pixel size: a continuous map has no cells to copy,
  // and evaluating every texel is what makes drawing cost (a 3D view redraws every step).
  if (!texture) {
    texture = std::make_shared<mrpt::img::CImage>(static_cast<unsigned>(w),
                                                  static_cast<unsigned>(ht), mrpt::img::CH_GRAY);
    // Rows in blocks of about 64k texels per batch query (one parallel region each, not one per
    // row). Texture row r holds y = min_y + (r + 1/2) h, as COccupancyGridMap2D's texture does.
    const int rowsPerBlock = std::max(1, (1 << 16) / w);
    PointSet<2> at(static_cast<Eigen::Index>(w) * rowsPerBlock, 2);
    Eigen::VectorXd p(at.rows());
    for (int r0 = 0; r0 < ht; r0 += rowsPerBlock) {
      const int rows = std::min(rowsPerBlock, ht - r0);
      const Eigen::Index n = static_cast<Eigen::Index>(rows) * w;
      for (int r = 0; r < rows; ++r)
        for (int c = 0; c < w; ++c) {
          const Eigen::Index k = static_cast<Eigen::Index>(r) * w + c;
          at(k, 0) = b.lo.x() + (c + 0.5) * h;
          at(k, 1) = b.lo.y() + (r0 + r + 0.5) * h;
        }
      map_.occupancyBatch(at.topRows(n), p.head(n));
      for (int r = 0; r < rows; ++r) {
        auto* line = texture->ptrLine<std::uint8_t>(static_cast<unsigned>(r0 + r));
        for (int c = 0; c < w; ++c)
          line[c] = static_cast<std::uint8_t>(
              std::lround(255.0 * (1.0 - p[static_cast<Eigen::Index>(r) * w + c])));
      }
    }
    std::lock_guard<std::mutex> lock(derived_.mutex);
    derived_.texture = texture;
    derived_.texturePixel = h;
  }
  auto plane = mrpt::opengl::CTexturedPlane::Create(
      static_cast<float>(b.lo.x()), static_cast<float>(b.lo.x() + w * h),
      static_cast<float>(b.lo.y()), static_cast<float>(b.lo.y() + ht * h));
  plane->assignImage(*texture);  // CImage copies are shallow: the cached pixels are shared
  o.insert(plane);
}

}  // namespace sfgmp::mrpt
