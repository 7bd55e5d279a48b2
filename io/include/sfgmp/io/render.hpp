#pragma once
/// \file render.hpp
/// \brief Raster pictures: the occupancy of a 2D field as an image (one pixel per cell, viridis),
/// paths, points and start/goal markers painted on it, written as PNG. Figures with axes,
/// colour bars, legends and text are made from these images and the tools' JSON by sfgmp.plot
/// (matplotlib, python/sfgmp/plot.py).

#include "sfgmp/occupancy_field.hpp"
#include "sfgmp/option_table.hpp"

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace sfgmp::io {

/// \brief An 8-bit RGB colour.
using Rgb = std::array<std::uint8_t, 3>;

/// \brief An RGB image, row 0 at the top.
struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> pixels;  ///< width * height * 3 bytes, row-major

  Image() = default;
  Image(int w, int h, Rgb background = {255, 255, 255});
  /// \brief Sets pixel (x, y) when it lies inside the image.
  void set(int x, int y, Rgb c);
  /// \brief Blends colour c over pixel (x, y) with opacity alpha in [0, 1].
  void blend(int x, int y, Rgb c, double alpha);
};

/// \brief Maps world coordinates (m) of a 2D box to pixels of an image region.
struct WorldToImage {
  Box<2> world;          ///< the world window shown
  int x0 = 0, y0 = 0;    ///< top-left pixel of the drawing area
  int width = 0, height = 0;  ///< size of the drawing area (pixels)
  /// \brief Pixel coordinates (column, row) of world point p (y up in the world, down in pixels).
  std::array<double, 2> operator()(const Vec<2>& p) const;
};

/// \brief Options of renderOccupancy (fields: OptionTable<io::RenderOptions>).
struct RenderOptions {
  double pixelSize = 0.05;

  /// \brief Throws InvalidArgument naming the first option out of range.
  void validate() const;
};

}  // namespace sfgmp::io

namespace sfgmp {

/// \brief The fields of io::RenderOptions.
template <>
struct OptionTable<io::RenderOptions> {
  static constexpr const char* name = "RenderOptions";
  template <class V>
  static void visit(V&& v) {
    v(field("pixelSize", &io::RenderOptions::pixelSize, "m",
            "metres per pixel (the window is rounded up to whole pixels)")
          .positive());
  }
};

}  // namespace sfgmp

namespace sfgmp::io {

inline void RenderOptions::validate() const { validateFields(*this); }

/// \brief A rendered 2D occupancy map and the mapping used for it, so overlays can be drawn.
struct MapImage {
  Image image;
  WorldToImage transform;
};

/// \brief Renders p(x) over `window`: ceil(extent / pixelSize) pixels per side, each the viridis
/// colour of p at the pixel's centre (free dark, unknown teal, occupied bright; NaN magenta);
/// the image is the window exactly (transform x0 = y0 = 0). Queries the field in parallel
/// batches.
MapImage renderOccupancy(const OccupancyField<2>& field, const Box<2>& window,
                         const RenderOptions& options = {});

/// \brief The horizontal slice z = const of a 3D field as a 2D field, for pictures of 3D maps:
/// p(x, y) = field(x, y, z), the gradient's x, y components, the field's x, y bounds.
class HorizontalSlice final : public OccupancyField<2> {
 public:
  /// \brief `field` (kept by reference: it must outlive this) at height z (m).
  HorizontalSlice(const OccupancyField<3>& field, double z);
  double occupancy(const Point& x) const override;
  double occupancy(const Point& x, Point& gradient) const override;
  using OccupancyField<2>::occupancyBatch;
  Box<2> bounds() const override;
  double resolution() const override { return field_.resolution(); }
  /// \brief The slice's height (m).
  double z() const { return z_; }

 private:
  const OccupancyField<3>& field_;
  double z_;
};

/// \brief Draws a polyline (N x 2 world points) of the given colour and width (pixels).
void drawPolyline(MapImage& map, const PointSet<2>& path, Rgb colour, double width = 2.0,
                  double alpha = 1.0);
/// \brief Draws points (N x 2) as small dots; colour per label when `labels` is given
/// (occupied red, free blue), else `colour`.
void drawPoints(MapImage& map, const PointSet<2>& points, const Eigen::VectorXi* labels,
                Rgb colour = {255, 0, 0}, int radius = 1, double alpha = 0.6);
/// \brief Marker shapes for start and goal (the paper uses a star and a pentagon).
enum class Marker { Star, Pentagon, Circle, Cross };
/// \brief Draws a marker of `size` pixels centred on world point p.
void drawMarker(MapImage& map, const Vec<2>& p, Marker marker, Rgb colour, int size = 9);
/// \brief Writes `image` as PNG to `path` atomically; throws std::runtime_error naming the path.
void writePng(const Image& image, const std::string& path);

}  // namespace sfgmp::io
