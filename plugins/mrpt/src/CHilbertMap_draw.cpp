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
  mrpt::img::CImage image(static_cast<unsigned>(w), static_cast<unsigned>(ht),
                          mrpt::img::CH_GRAY);
  PointSet<2> row(w, 2);
  Eigen::VectorXd p(w);
  for (int c = 0; c < w; ++c) row(c, 0) = b.lo.x() + (c + 0.5) * h;
  // Texture row r holds y = min_y + (r + 1/2) h, as COccupancyGridMap2D's texture does.
  for (int r = 0; r < ht; ++r) {
    row.col(1).setConstant(b.lo.y() + (r + 0.5) * h);
    map_.occupancyBatch(row, p);
    auto* line = image.ptrLine<std::uint8_t>(static_cast<unsigned>(r));
    for (int c = 0; c < w; ++c)
      line[c] = static_cast<std::uint8_t>(std::lround(255.0 * (1.0 - p[c])));
  }
  auto plane = mrpt::opengl::CTexturedPlane::Create(
      static_cast<float>(b.lo.x()), static_cast<float>(b.lo.x() + w * h),
      static_cast<float>(b.lo.y()), static_cast<float>(b.lo.y() + ht * h));
  plane->assignImage(std::move(image));
  o.insert(plane);
}

}  // namespace sfgmp::mrpt
