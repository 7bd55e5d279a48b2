/// \file render.cpp
/// \brief Occupancy rasters, overlays (paths, points, markers) and PNG output (stb_image_write).
///
/// Colour map: viridis (van der Walt & Smith, matplotlib's default; CC0), sampled at 33 knots and
/// interpolated linearly (at most 2.5/255 from the full table). It is perceptually uniform and
/// reads correctly in greyscale and for common colour-vision deficiencies: free space (p = 0) is
/// dark purple, unknown (p = 0.5) teal, occupied (p = 1) bright yellow, so the unknown level is
/// distinct from both ends. Values outside [0, 1] are clamped; NaN is painted magenta so it
/// cannot pass for a probability. Axes, colour bars, titles and plots are sfgmp.plot's
/// (matplotlib, python/sfgmp/plot.py); this file only paints pixels.

#include "sfgmp/io/render.hpp"

#include "sfgmp/io/atomic_file.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#pragma GCC diagnostic ignored "-Wsign-compare"
#pragma GCC diagnostic ignored "-Wunused-parameter"
#pragma GCC diagnostic ignored "-Wimplicit-fallthrough"
#define STB_IMAGE_WRITE_IMPLEMENTATION
#define STB_IMAGE_WRITE_STATIC
#define STBI_WRITE_NO_STDIO
#include <stb_image_write.h>
#pragma GCC diagnostic pop

namespace sfgmp::io {
namespace {

constexpr long kMaxPixels = 400L * 1000 * 1000;  // 400 megapixels: far above any sensible figure
constexpr int kMaxSide = 32768;

const Rgb kBlack = {0, 0, 0};
const Rgb kNaN = {255, 0, 255};

// Viridis at t = k / 32, k = 0..32.
const std::uint8_t kViridis[33][3] = {
    {68, 1, 84},    {71, 13, 96},   {72, 24, 106},  {72, 35, 116},  {71, 45, 123},  {69, 55, 129},
    {66, 64, 134},  {62, 73, 137},  {59, 82, 139},  {55, 91, 141},  {51, 99, 141},  {47, 107, 142},
    {44, 114, 142}, {41, 122, 142}, {38, 130, 142}, {35, 137, 142}, {33, 145, 140}, {31, 152, 139},
    {31, 160, 136}, {34, 167, 133}, {40, 174, 128}, {50, 182, 122}, {63, 188, 115}, {78, 195, 107},
    {94, 201, 98},  {112, 207, 87}, {132, 212, 75}, {152, 216, 62}, {173, 220, 48}, {194, 223, 35},
    {216, 226, 25}, {236, 229, 27}, {253, 231, 37}};

Rgb colourMap(double p) {
  if (std::isnan(p)) return kNaN;
  const double t = std::clamp(p, 0.0, 1.0) * 32.0;
  const int k = std::min(31, static_cast<int>(t));
  const double f = t - k;
  Rgb c;
  for (int i = 0; i < 3; ++i)
    c[static_cast<std::size_t>(i)] =
        static_cast<std::uint8_t>(std::lround(kViridis[k][i] * (1 - f) + kViridis[k + 1][i] * f));
  return c;
}

void checkSize(long w, long h, const char* what) {
  if (w < 0 || h < 0 || w > kMaxSide || h > kMaxSide || w * h > kMaxPixels)
    throw InvalidArgument(std::string(what) + ": image size " + std::to_string(w) + " x " +
                          std::to_string(h) + " is out of range (each side at most " +
                          std::to_string(kMaxSide) + " pixels)");
}

// Coverage mask over a clip rectangle, blended once so overlapping pieces do not darken.
class Mask {
 public:
  Mask(int x0, int y0, int x1, int y1)
      : x0_(std::min(x0, x1)),
        y0_(std::min(y0, y1)),
        w_(std::max(0, x1 - x0)),
        h_(std::max(0, y1 - y0)),
        cover_(static_cast<std::size_t>(w_) * static_cast<std::size_t>(h_), 0.0f) {}

  void add(int x, int y, double c) {
    if (x < x0_ || y < y0_ || x >= x0_ + w_ || y >= y0_ + h_ || c <= 0) return;
    float& slot = cover_[static_cast<std::size_t>(y - y0_) * static_cast<std::size_t>(w_) +
                         static_cast<std::size_t>(x - x0_)];
    slot = std::max(slot, static_cast<float>(std::min(c, 1.0)));
  }

  // Thick segment from (ax, ay) to (bx, by), pixel centres at integer + 0.5.
  void segment(double ax, double ay, double bx, double by, double width) {
    const double r = width / 2;
    const int xmin = static_cast<int>(std::floor(std::min(ax, bx) - r - 1));
    const int xmax = static_cast<int>(std::ceil(std::max(ax, bx) + r + 1));
    const int ymin = static_cast<int>(std::floor(std::min(ay, by) - r - 1));
    const int ymax = static_cast<int>(std::ceil(std::max(ay, by) + r + 1));
    const double dx = bx - ax, dy = by - ay;
    const double len2 = dx * dx + dy * dy;
    for (int y = std::max(ymin, y0_); y <= std::min(ymax, y0_ + h_ - 1); ++y)
      for (int x = std::max(xmin, x0_); x <= std::min(xmax, x0_ + w_ - 1); ++x) {
        const double px = x + 0.5 - ax, py = y + 0.5 - ay;
        const double t = len2 > 0 ? std::clamp((px * dx + py * dy) / len2, 0.0, 1.0) : 0.0;
        const double ex = px - t * dx, ey = py - t * dy;
        const double d = std::sqrt(ex * ex + ey * ey);
        add(x, y, std::clamp(r + 0.5 - d, 0.0, 1.0));
      }
  }

  // Filled disc.
  void disc(double cx, double cy, double radius) { segment(cx, cy, cx, cy, 2 * radius); }

  // Filled polygon (even-odd rule), 4 x 4 supersampled.
  void polygon(const std::vector<std::array<double, 2>>& v) {
    if (v.size() < 3) return;
    double xmin = v[0][0], xmax = v[0][0], ymin = v[0][1], ymax = v[0][1];
    for (const auto& p : v) {
      xmin = std::min(xmin, p[0]);
      xmax = std::max(xmax, p[0]);
      ymin = std::min(ymin, p[1]);
      ymax = std::max(ymax, p[1]);
    }
    for (int y = std::max(static_cast<int>(std::floor(ymin)), y0_);
         y <= std::min(static_cast<int>(std::ceil(ymax)), y0_ + h_ - 1); ++y)
      for (int x = std::max(static_cast<int>(std::floor(xmin)), x0_);
           x <= std::min(static_cast<int>(std::ceil(xmax)), x0_ + w_ - 1); ++x) {
        int inside = 0;
        for (int sy = 0; sy < 4; ++sy)
          for (int sx = 0; sx < 4; ++sx) {
            const double px = x + (sx + 0.5) / 4, py = y + (sy + 0.5) / 4;
            bool in = false;
            for (std::size_t i = 0, j = v.size() - 1; i < v.size(); j = i++) {
              if ((v[i][1] > py) != (v[j][1] > py) &&
                  px < (v[j][0] - v[i][0]) * (py - v[i][1]) / (v[j][1] - v[i][1]) + v[i][0])
                in = !in;
            }
            inside += in ? 1 : 0;
          }
        add(x, y, inside / 16.0);
      }
  }

  void blendInto(Image& image, Rgb colour, double alpha) const {
    for (int y = 0; y < h_; ++y)
      for (int x = 0; x < w_; ++x) {
        const float c = cover_[static_cast<std::size_t>(y) * static_cast<std::size_t>(w_) +
                               static_cast<std::size_t>(x)];
        if (c > 0) image.blend(x0_ + x, y0_ + y, colour, alpha * c);
      }
  }

 private:
  int x0_, y0_, w_, h_;
  std::vector<float> cover_;
};

// A polyline (pixel coordinates); a non-finite vertex breaks the line.
void polylineInto(Mask& mask, const std::vector<std::array<double, 2>>& pts, double width) {
  for (std::size_t i = 1; i < pts.size(); ++i) {
    const auto& a = pts[i - 1];
    const auto& b = pts[i];
    if (!std::isfinite(a[0]) || !std::isfinite(a[1]) || !std::isfinite(b[0]) ||
        !std::isfinite(b[1]))
      continue;
    mask.segment(a[0], a[1], b[0], b[1], width);
  }
}

}  // namespace

// --- Image ------------------------------------------------------------------------------------

Image::Image(int w, int h, Rgb background) : width(w), height(h) {
  checkSize(w, h, "Image");
  pixels.resize(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 3);
  for (std::size_t i = 0; i < pixels.size(); i += 3) {
    pixels[i] = background[0];
    pixels[i + 1] = background[1];
    pixels[i + 2] = background[2];
  }
}

void Image::set(int x, int y, Rgb c) {
  if (x < 0 || y < 0 || x >= width || y >= height) return;
  const std::size_t i = (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
                         static_cast<std::size_t>(x)) *
                        3;
  pixels[i] = c[0];
  pixels[i + 1] = c[1];
  pixels[i + 2] = c[2];
}

void Image::blend(int x, int y, Rgb c, double alpha) {
  if (x < 0 || y < 0 || x >= width || y >= height || !(alpha > 0)) return;
  alpha = std::min(alpha, 1.0);
  const std::size_t i = (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
                         static_cast<std::size_t>(x)) *
                        3;
  for (int k = 0; k < 3; ++k) {
    const double v = pixels[i + static_cast<std::size_t>(k)] * (1 - alpha) +
                     c[static_cast<std::size_t>(k)] * alpha;
    pixels[i + static_cast<std::size_t>(k)] =
        static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.0, 255.0)));
  }
}

std::array<double, 2> WorldToImage::operator()(const Vec<2>& p) const {
  const Vec<2> size = world.size();
  const double sx = size[0] > 0 ? width / size[0] : 0.0;
  const double sy = size[1] > 0 ? height / size[1] : 0.0;
  return {x0 + (p[0] - world.lo[0]) * sx, y0 + (world.hi[1] - p[1]) * sy};
}

// --- occupancy image --------------------------------------------------------------------------

MapImage renderOccupancy(const OccupancyField<2>& field, const Box<2>& window,
                         const RenderOptions& options) {
  options.validate();
  const Vec<2> size = window.size();
  if (!window.lo.allFinite() || !window.hi.allFinite() || !(size[0] > 0) || !(size[1] > 0))
    throw InvalidArgument("renderOccupancy: the window must have positive, finite extent");
  const double wf = std::ceil(size[0] / options.pixelSize - 1e-9);
  const double hf = std::ceil(size[1] / options.pixelSize - 1e-9);
  if (wf > kMaxSide || hf > kMaxSide)
    throw InvalidArgument("renderOccupancy: " + std::to_string(size[0]) + " x " +
                          std::to_string(size[1]) + " m at " + std::to_string(options.pixelSize) +
                          " m/pixel is more than " + std::to_string(kMaxSide) + " pixels per side");
  const int w = std::max(1, static_cast<int>(wf));
  const int h = std::max(1, static_cast<int>(hf));

  MapImage out;
  out.image = Image(w, h);
  out.transform.world = window;
  out.transform.width = w;
  out.transform.height = h;
  Image& img = out.image;

  // p(x) at pixel centres, a band of rows at a time (the batch query is parallel).
  const int band = std::max(1, std::min(h, 65536 / w + 1));
  PointSet<2> query(static_cast<Eigen::Index>(band) * w, 2);
  Eigen::VectorXd p(static_cast<Eigen::Index>(band) * w);
  for (int r0 = 0; r0 < h; r0 += band) {
    const int rows = std::min(band, h - r0);
    const Eigen::Index n = static_cast<Eigen::Index>(rows) * w;
    for (int r = 0; r < rows; ++r) {
      const double y = window.hi[1] - (r0 + r + 0.5) * size[1] / h;
      for (int c = 0; c < w; ++c) {
        const Eigen::Index k = static_cast<Eigen::Index>(r) * w + c;
        query(k, 0) = window.lo[0] + (c + 0.5) * size[0] / w;
        query(k, 1) = y;
      }
    }
    field.occupancyBatch(query.topRows(n), p.head(n));
    for (int r = 0; r < rows; ++r)
      for (int c = 0; c < w; ++c)
        img.set(c, r0 + r, colourMap(p[static_cast<Eigen::Index>(r) * w + c]));
  }
  return out;
}

// --- overlays ---------------------------------------------------------------------------------

void drawPolyline(MapImage& map, const PointSet<2>& path, Rgb colour, double width, double alpha) {
  if (!(width > 0))
    throw InvalidArgument("drawPolyline: width must be > 0, got " + std::to_string(width));
  if (path.rows() == 0) return;
  std::vector<std::array<double, 2>> pts(static_cast<std::size_t>(path.rows()));
  for (Eigen::Index i = 0; i < path.rows(); ++i)
    pts[static_cast<std::size_t>(i)] = map.transform(path.row(i).transpose());
  const WorldToImage& t = map.transform;
  Mask mask(t.x0, t.y0, t.x0 + t.width, t.y0 + t.height);
  if (pts.size() == 1)
    mask.disc(pts[0][0], pts[0][1], width / 2);
  else
    polylineInto(mask, pts, width);
  mask.blendInto(map.image, colour, alpha);
}

void drawPoints(MapImage& map, const PointSet<2>& points, const Eigen::VectorXi* labels, Rgb colour,
                int radius, double alpha) {
  if (labels != nullptr && labels->size() != points.rows())
    throw InvalidArgument("drawPoints: " + std::to_string(labels->size()) + " labels for " +
                          std::to_string(points.rows()) + " points");
  if (radius < 0)
    throw InvalidArgument("drawPoints: radius must be >= 0, got " + std::to_string(radius));
  const WorldToImage& t = map.transform;
  const Rgb occupied = {220, 30, 30}, free = {30, 90, 230};
  // One mask per colour so overlapping dots of one class do not stack up.
  Mask first(t.x0, t.y0, t.x0 + t.width, t.y0 + t.height);
  Mask second(t.x0, t.y0, t.x0 + t.width, t.y0 + t.height);
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    if (!points.row(i).allFinite()) continue;
    const auto p = t(points.row(i).transpose());
    Mask& m = (labels != nullptr && (*labels)[i] == 1) ? second : first;
    m.disc(p[0], p[1], radius + 0.5);
  }
  if (labels != nullptr) {
    first.blendInto(map.image, free, alpha);
    second.blendInto(map.image, occupied, alpha);
  } else {
    first.blendInto(map.image, colour, alpha);
  }
}

void drawMarker(MapImage& map, const Vec<2>& p, Marker marker, Rgb colour, int size) {
  if (size < 1) throw InvalidArgument("drawMarker: size must be >= 1, got " + std::to_string(size));
  const auto c = map.transform(p);
  const double r = size / 2.0 + 1;
  const int pad = size + 4;
  const int cx = static_cast<int>(c[0]), cy = static_cast<int>(c[1]);
  Mask outline(cx - pad, cy - pad, cx + pad + 1, cy + pad + 1);
  Mask fill(cx - pad, cy - pad, cx + pad + 1, cy + pad + 1);
  std::vector<std::array<double, 2>> outer, inner;
  auto regular = [&](int k, double radius, double innerRatio,
                     std::vector<std::array<double, 2>>& v) {
    v.clear();
    const int n = innerRatio > 0 ? 2 * k : k;
    for (int i = 0; i < n; ++i) {
      const double a = -M_PI / 2 + i * 2 * M_PI / n;
      const double rr = (innerRatio > 0 && i % 2 == 1) ? radius * innerRatio : radius;
      v.push_back({c[0] + rr * std::cos(a), c[1] + rr * std::sin(a)});
    }
  };
  switch (marker) {
    case Marker::Star:
      regular(5, r + 1.5, 0.45, outer);
      regular(5, r, 0.45, inner);
      outline.polygon(outer);
      fill.polygon(inner);
      break;
    case Marker::Pentagon:
      regular(5, r + 1.2, 0, outer);
      regular(5, r, 0, inner);
      outline.polygon(outer);
      fill.polygon(inner);
      break;
    case Marker::Circle:
      outline.disc(c[0], c[1], r + 1.2);
      fill.disc(c[0], c[1], r);
      break;
    case Marker::Cross: {
      const double w = std::max(2.0, size / 4.0);
      outline.segment(c[0] - r, c[1] - r, c[0] + r, c[1] + r, w + 2);
      outline.segment(c[0] - r, c[1] + r, c[0] + r, c[1] - r, w + 2);
      fill.segment(c[0] - r, c[1] - r, c[0] + r, c[1] + r, w);
      fill.segment(c[0] - r, c[1] + r, c[0] + r, c[1] - r, w);
      break;
    }
  }
  outline.blendInto(map.image, kBlack, 1.0);
  fill.blendInto(map.image, colour, 1.0);
}

void writePng(const Image& image, const std::string& path) {
  if (image.width <= 0 || image.height <= 0 ||
      image.pixels.size() !=
          static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height) * 3)
    throw InvalidArgument("writePng: '" + path +
                          "': the image is empty or its pixel buffer has the wrong size");
  std::string bytes;
  auto sink = [](void* context, void* data, int size) {
    static_cast<std::string*>(context)->append(static_cast<const char*>(data),
                                               static_cast<std::size_t>(size));
  };
  if (stbi_write_png_to_func(sink, &bytes, image.width, image.height, 3, image.pixels.data(),
                             image.width * 3) == 0)
    throw std::runtime_error("cannot write '" + path + "': PNG encoding failed");
  writeFileAtomic(path, bytes.data(), bytes.size());
}

HorizontalSlice::HorizontalSlice(const OccupancyField<3>& field, double z) : field_(field), z_(z) {
  if (!std::isfinite(z)) throw InvalidArgument("HorizontalSlice: the height must be finite");
}

double HorizontalSlice::occupancy(const Point& x) const {
  return field_.occupancy(Vec<3>(x[0], x[1], z_));
}

double HorizontalSlice::occupancy(const Point& x, Point& gradient) const {
  Vec<3> g;
  const double p = field_.occupancy(Vec<3>(x[0], x[1], z_), g);
  gradient = g.head<2>();
  return p;
}

Box<2> HorizontalSlice::bounds() const {
  const Box<3> b = field_.bounds();
  return {b.lo.head<2>(), b.hi.head<2>()};
}

}  // namespace sfgmp::io
