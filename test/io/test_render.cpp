/// \file test_render.cpp
/// \brief Rendering: the raster is the window exactly with viridis(p) per pixel, overlays land
/// where the world says, and PNGs decode back to the same pixels.

#include "sfgmp/io/render.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wsign-compare"
#pragma GCC diagnostic ignored "-Wunused-parameter"
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#pragma GCC diagnostic ignored "-Wimplicit-fallthrough"
#define STB_IMAGE_IMPLEMENTATION
#define STB_IMAGE_STATIC
#define STBI_ONLY_PNG
#include <stb_image.h>
#pragma GCC diagnostic pop

namespace sfgmp::io {
namespace {

// p(x, y) = x / 10 on [0, 10] x [0, 5]: a left-to-right ramp with a known value at every pixel.
class Ramp final : public OccupancyField<2> {
 public:
  double occupancy(const Point& x) const override { return x[0] / 10.0; }
  double occupancy(const Point& x, Point& g) const override {
    g = Point(0.1, 0.0);
    return x[0] / 10.0;
  }
  Box<2> bounds() const override { return {Vec<2>(0, 0), Vec<2>(10, 5)}; }
  double resolution() const override { return 0.05; }
};

Rgb pixel(const Image& img, int x, int y) {
  const std::size_t i = (static_cast<std::size_t>(y) * static_cast<std::size_t>(img.width) +
                         static_cast<std::size_t>(x)) *
                        3;
  return {img.pixels[i], img.pixels[i + 1], img.pixels[i + 2]};
}

int distance(Rgb a, Rgb b) {
  int d = 0;
  for (int k = 0; k < 3; ++k)
    d = std::max(
        d, std::abs(int(a[static_cast<std::size_t>(k)]) - int(b[static_cast<std::size_t>(k)])));
  return d;
}

double luminance(Rgb c) { return 0.299 * c[0] + 0.587 * c[1] + 0.114 * c[2]; }

MapImage rampImage() {
  RenderOptions o;
  o.pixelSize = 0.05;
  return renderOccupancy(Ramp(), Ramp().bounds(), o);
}

TEST(Render, OccupancyUsesViridisAtKnownValues) {
  const MapImage m = rampImage();
  EXPECT_EQ(m.transform.width, 200);
  EXPECT_EQ(m.transform.height, 100);
  const int row = m.transform.y0 + 50;
  const int x0 = m.transform.x0;
  // matplotlib's viridis at 0, 0.5 and 1.
  EXPECT_LE(distance(pixel(m.image, x0, row), {68, 1, 84}), 3);
  EXPECT_LE(distance(pixel(m.image, x0 + 99, row), {33, 145, 140}), 4);
  EXPECT_LE(distance(pixel(m.image, x0 + 199, row), {253, 231, 37}), 3);
  // Unknown (0.5) is far from both free and occupied.
  EXPECT_GT(distance(pixel(m.image, x0 + 100, row), pixel(m.image, x0, row)), 100);
  EXPECT_GT(distance(pixel(m.image, x0 + 100, row), pixel(m.image, x0 + 199, row)), 80);
  // Lightness increases monotonically with p along the row; rows are identical (p ignores y).
  for (int c = 1; c < 200; ++c) {
    EXPECT_GE(luminance(pixel(m.image, x0 + c, row)) + 1.0,
              luminance(pixel(m.image, x0 + c - 1, row)))
        << c;
    EXPECT_EQ(pixel(m.image, x0 + c, m.transform.y0), pixel(m.image, x0 + c, m.transform.y0 + 99));
  }
  // Transform: world corners to the drawing area's corners.
  const auto tl = m.transform(Vec<2>(0, 5));
  const auto br = m.transform(Vec<2>(10, 0));
  EXPECT_DOUBLE_EQ(tl[0], x0);
  EXPECT_DOUBLE_EQ(tl[1], m.transform.y0);
  EXPECT_DOUBLE_EQ(br[0], x0 + 200);
  EXPECT_DOUBLE_EQ(br[1], m.transform.y0 + 100);
}

TEST(Render, TheImageIsTheWindowOnePixelPerCell) {
  const MapImage m = rampImage();
  // 10 m x 5 m at 0.05 m: 200 x 100 pixels and nothing else (no margins, bars or text).
  EXPECT_EQ(m.image.width, 200);
  EXPECT_EQ(m.image.height, 100);
  EXPECT_EQ(m.transform.x0, 0);
  EXPECT_EQ(m.transform.y0, 0);
  // A window that is not a whole number of pixels is rounded up; p is sampled at the centres.
  RenderOptions o;
  o.pixelSize = 0.3;
  const MapImage odd = renderOccupancy(Ramp(), Box<2>{Vec<2>(0, 0), Vec<2>(10, 1)}, o);
  EXPECT_EQ(odd.image.width, 34);  // ceil(10 / 0.3)
  EXPECT_EQ(odd.image.height, 4);  // ceil(1 / 0.3)
  // Columns are sampled at their centres x = (c + 0.5) 10 / 34: p from 0.015 to 0.985, so the
  // first is near viridis' dark end, the last near its bright end, lightness rising between.
  EXPECT_LE(distance(pixel(odd.image, 0, 0), {68, 1, 84}), 10);
  EXPECT_LE(distance(pixel(odd.image, 33, 0), {253, 231, 37}), 10);
  for (int c = 1; c < odd.image.width; ++c)
    EXPECT_GT(luminance(pixel(odd.image, c, 0)), luminance(pixel(odd.image, c - 1, 0))) << c;
  for (int y = 0; y < odd.image.height; ++y)
    EXPECT_EQ(pixel(odd.image, 0, y), pixel(odd.image, 0, 0));  // p ignores y
}

TEST(Render, PngDecodesToTheSamePixels) {
  test::TempDir dir;
  MapImage m = rampImage();
  PointSet<2> path(3, 2);
  path << 1, 1, 5, 4, 9, 1;
  drawPolyline(m, path, {255, 255, 255}, 3.0);
  drawMarker(m, Vec<2>(1, 1), Marker::Star, {255, 0, 0}, 13);
  drawMarker(m, Vec<2>(9, 1), Marker::Pentagon, {0, 255, 255}, 13);
  const std::string file = dir.file("ramp.png");
  writePng(m.image, file);
  const std::string bytes = test::readBytes(file);
  int w = 0, h = 0, channels = 0;
  unsigned char* data = stbi_load_from_memory(reinterpret_cast<const unsigned char*>(bytes.data()),
                                              static_cast<int>(bytes.size()), &w, &h, &channels, 3);
  ASSERT_NE(data, nullptr) << stbi_failure_reason();
  EXPECT_EQ(w, m.image.width);
  EXPECT_EQ(h, m.image.height);
  EXPECT_EQ(channels, 3);
  EXPECT_TRUE(std::equal(data, data + static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 3,
                         m.image.pixels.begin()));
  stbi_image_free(data);
}

TEST(Render, OverlaysLandWhereTheWorldSays) {
  MapImage m = rampImage();
  const MapImage before = m;
  PointSet<2> line(2, 2);
  line << 1, 2.5, 9, 2.5;
  drawPolyline(m, line, {255, 0, 0}, 3.0);
  const auto mid = m.transform(Vec<2>(5, 2.5));
  EXPECT_EQ(pixel(m.image, int(mid[0]), int(mid[1])), (Rgb{255, 0, 0}));
  EXPECT_EQ(pixel(m.image, int(mid[0]), int(mid[1]) - 10),
            pixel(before.image, int(mid[0]), int(mid[1]) - 10));
  // Markers: the centre takes the marker colour, a pixel well outside is untouched.
  drawMarker(m, Vec<2>(3, 4), Marker::Star, {0, 255, 0}, 15);
  const auto c = m.transform(Vec<2>(3, 4));
  EXPECT_EQ(pixel(m.image, int(c[0]), int(c[1])), (Rgb{0, 255, 0}));
  EXPECT_EQ(pixel(m.image, int(c[0]) + 20, int(c[1])),
            pixel(before.image, int(c[0]) + 20, int(c[1])));
  for (Marker mk : {Marker::Pentagon, Marker::Circle, Marker::Cross}) {
    drawMarker(m, Vec<2>(7, 4), mk, {0, 0, 255}, 11);
    const auto q = m.transform(Vec<2>(7, 4));
    EXPECT_EQ(pixel(m.image, int(q[0]), int(q[1])), (Rgb{0, 0, 255}));
  }
  // Points: labelled colours.
  PointSet<2> pts(2, 2);
  pts << 2, 1, 8, 1;
  Eigen::VectorXi labels(2);
  labels << 1, 0;
  drawPoints(m, pts, &labels, {0, 0, 0}, 2, 1.0);
  const auto po = m.transform(Vec<2>(2, 1)), pf = m.transform(Vec<2>(8, 1));
  const Rgb occ = pixel(m.image, int(po[0]), int(po[1])),
            fr = pixel(m.image, int(pf[0]), int(pf[1]));
  EXPECT_GT(occ[0], 200);
  EXPECT_LT(occ[2], 80);
  EXPECT_GT(fr[2], 200);
  EXPECT_LT(fr[0], 80);
  Eigen::VectorXi wrong(1);
  EXPECT_THROW(drawPoints(m, pts, &wrong), InvalidArgument);
  // Nothing is drawn outside the map area.
  PointSet<2> outside(2, 2);
  outside << -50, -50, -40, -40;
  const Image snapshot = m.image;
  drawPolyline(m, outside, {255, 0, 0}, 5.0);
  EXPECT_EQ(m.image.pixels, snapshot.pixels);
}

TEST(Render, BadArgumentsAndPaths) {
  RenderOptions o;
  o.pixelSize = 0;
  EXPECT_THROW(renderOccupancy(Ramp(), Ramp().bounds(), o), InvalidArgument);
  o.pixelSize = 1e-6;
  EXPECT_THROW(renderOccupancy(Ramp(), Ramp().bounds(), o), InvalidArgument);
  EXPECT_THROW(renderOccupancy(Ramp(), Box<2>{Vec<2>(1, 1), Vec<2>(1, 2)}), InvalidArgument);
  EXPECT_THROW(writePng(Image(), "x.png"), InvalidArgument);
  test::TempDir dir;
  const std::string path = dir.file("missing/out.png");
  try {
    writePng(Image(4, 4), path);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos);
  }
  EXPECT_THROW(Image(-1, 5), InvalidArgument);
}

}  // namespace
}  // namespace sfgmp::io
