/// \file bind_render.cpp
/// \brief Bindings of sfgmp/io/render.hpp: occupancy rasters with overlays, as numpy arrays or
/// PNG files (the pictures `sfgmp render` draws; sfgmp.plot adds axes and text with matplotlib).

#include "bind_common.hpp"
#include "bind_options.hpp"
#include "bind_modules.hpp"
#include "map_guard.hpp"

#include "sfgmp/io/render.hpp"

namespace sfgmp::python {

namespace {

py::array_t<std::uint8_t> imageToNumpy(const io::Image& image) {
  py::array_t<std::uint8_t> out({static_cast<py::ssize_t>(image.height),
                                 static_cast<py::ssize_t>(image.width), py::ssize_t(3)});
  std::copy(image.pixels.begin(), image.pixels.end(), out.mutable_data());
  return out;
}

io::Image numpyToImage(py::handle obj) {
  auto a = py::array_t<std::uint8_t, py::array::c_style>::ensure(obj);
  if (!a || !py::isinstance<py::array>(obj) ||
      py::reinterpret_borrow<py::array>(obj).dtype().kind() != 'u' ||
      py::reinterpret_borrow<py::array>(obj).dtype().itemsize() != 1) {
    PyErr_Clear();
    throw py::value_error("image must be a uint8 array of shape (H, W, 3)");
  }
  if (a.ndim() != 3 || a.shape(2) != 3)
    throw py::value_error("image must have shape (H, W, 3), got shape " + shapeString(a));
  io::Image image(static_cast<int>(a.shape(1)), static_cast<int>(a.shape(0)));
  std::copy(a.data(), a.data() + a.size(), image.pixels.begin());
  return image;
}

io::Marker markerFromString(const std::string& s) {
  if (s == "star") return io::Marker::Star;
  if (s == "pentagon") return io::Marker::Pentagon;
  if (s == "circle") return io::Marker::Circle;
  if (s == "cross") return io::Marker::Cross;
  throw InvalidArgument("unknown marker '" + s + "' (expected star, pentagon, circle or cross)");
}

}  // namespace

void bindRender(py::module_& m) {
  bindOptions<io::RenderOptions>(m, "RenderOptions", "Options of render_occupancy.");

  py::class_<io::MapImage>(m, "MapImage",
                           "A rendered 2D occupancy raster (viridis: free dark, unknown teal, "
                           "occupied yellow; one pixel per cell of the window) with the "
                           "world-to-pixel mapping, for overlays. Colours are (r, g, b) tuples "
                           "of 0..255.")
      .def_property_readonly("image", [](const io::MapImage& mi) { return imageToNumpy(mi.image); },
                             "The pixels, shape (H, W, 3) uint8 (a copy), row 0 at the top.")
      .def(
          "to_pixels",
          [](const io::MapImage& mi, ArrayLike points) {
            PointsIn<2> in(points, "points");
            auto out = newMatrix(in.rows(), 2);
            auto o = mapPoints<2>(out);
            for (Eigen::Index i = 0; i < in.rows(); ++i) {
              const auto px = mi.transform(in.view().row(i).transpose());
              o(i, 0) = px[0];
              o(i, 1) = px[1];
            }
            return out;
          },
          py::arg("points"), "Pixel coordinates (column, row) of world points (N, 2).")
      .def(
          "draw_polyline",
          [](io::MapImage& mi, PathLike path, io::Rgb colour, double width, double alpha) {
            io::drawPolyline(mi, PointsIn<2>(path, "path").copy(), colour, width, alpha);
          },
          py::arg("path"), py::arg("colour") = io::Rgb{255, 255, 255}, py::arg("width") = 2.0,
          py::arg("alpha") = 1.0, "Draws a polyline (N, 2) in world coordinates.")
      .def(
          "draw_points",
          [](io::MapImage& mi, ArrayLike points, ArrayLike labels, io::Rgb colour, int radius,
             double alpha) {
            PointsIn<2> in(points, "points");
            if (labels.is_none()) {
              io::drawPoints(mi, in.copy(), nullptr, colour, radius, alpha);
            } else {
              const Eigen::VectorXi l = toLabels(labels, "labels", in.rows());
              io::drawPoints(mi, in.copy(), &l, colour, radius, alpha);
            }
          },
          py::arg("points"), py::arg("labels") = py::none(), py::arg("colour") = io::Rgb{255, 0, 0},
          py::arg("radius") = 1, py::arg("alpha") = 0.6,
          "Draws points (N, 2) as dots: occupied red / free blue when labels are given, else "
          "`colour`.")
      .def(
          "draw_marker",
          [](io::MapImage& mi, ArrayLike p, const std::string& marker, io::Rgb colour, int size) {
            io::drawMarker(mi, toPoint<2>(p, "p"), markerFromString(marker), colour, size);
          },
          py::arg("p"), py::arg("marker") = "star", py::arg("colour") = io::Rgb{255, 255, 255},
          py::arg("size") = 9,
          "Draws a marker ('star', 'pentagon', 'circle' or 'cross') of `size` pixels at world "
          "point p.")
      .def(
          "save_png",
          [](const io::MapImage& mi, PathLike path) {
            const std::string p = toPath(path);
            withFile(p, FileAccess::Write, [&] { io::writePng(mi.image, p); });
          },
          py::arg("path"), "Writes the image as PNG, atomically; OSError when it cannot.");

  m.def(
      "render_occupancy",
      [](const OccupancyField<2>& field, const std::optional<Box<2>>& window,
         const std::optional<io::RenderOptions>& options) {
        const Box<2> w = window.value_or(field.bounds());
        const io::RenderOptions o = options.value_or(io::RenderOptions{});
        py::gil_scoped_release release;
        const ReadLock lock(field);
        return io::renderOccupancy(field, w, o);
      },
      py::arg("field"), py::arg("window") = py::none(), py::arg("options") = py::none(),
      "The compiled half of sfgmp.render_occupancy (python/sfgmp/_keywords.py), which "
      "documents it and also takes the RenderOptions fields by keyword.");
  m.def(
      "write_png",
      [](ArrayLike image, PathLike path) {
        const io::Image img = numpyToImage(image);
        const std::string p = toPath(path);
        withFile(p, FileAccess::Write, [&] { io::writePng(img, p); });
      },
      py::arg("image"), py::arg("path"),
      "Writes a (H, W, 3) uint8 array as PNG, atomically; OSError when it cannot.");
}

}  // namespace sfgmp::python
