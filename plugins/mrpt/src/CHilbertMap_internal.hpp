#pragma once
/// \file CHilbertMap_internal.hpp
/// \brief Helpers shared by the CHilbertMap_*.cpp files (private to the plugin).

#include "sfgmp/hilbert_map.hpp"

#include <algorithm>

namespace sfgmp::mrpt::detail {

/// \brief An untrained map with `options` over `extent`: sparse features on the grid over the
/// extent, Nystrom inducing points on a regular grid over it (no data yet), Fourier features
/// drawn with options.seed. Throws InvalidArgument on bad options or an empty extent.
HilbertMap<2> makeEmptyMap(const HilbertMapOptions& options, const Box<2>& extent);

/// \brief [-10, 10] x [-10, 10] m, the extent of a default-constructed map.
inline Box<2> defaultExtent() {
  Box<2> b;
  b.lo = Vec<2>(-10, -10);
  b.hi = Vec<2>(10, 10);
  return b;
}

/// \brief The pixel size honouring the cap on the image side (pixels per side).
inline double effectivePixel(const Box<2>& b, double pixel, int maxPixels) {
  return std::max(pixel, b.size().maxCoeff() / maxPixels);
}

}  // namespace sfgmp::mrpt::detail
