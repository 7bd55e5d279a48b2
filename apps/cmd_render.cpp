/// \file cmd_render.cpp
/// \brief `sfgmp render`: the occupancy raster of a map, optionally with points over it.

#include "command.hpp"

#include "sfgmp/io/dataset_file.hpp"
#include "sfgmp/io/map_file.hpp"
#include "sfgmp/io/render.hpp"

#include <iostream>
#include <memory>
#include <sstream>

namespace sfgmp::cli {
namespace {

struct RenderCmdOptions {
  CommonOptions common;
  std::string map, output, points, window;
  double pixelSize = 0.05;
  double z = 0;
  int maxPoints = 200000;
};

void run(const RenderCmdOptions& o) {
  const io::MapFile mf = io::loadMap(resolveInput(o.map, o.common));
  std::unique_ptr<io::HorizontalSlice> slice;
  const OccupancyField<2>* field = mf.map2.get();
  if (mf.dimension == 3) {
    slice = std::make_unique<io::HorizontalSlice>(*mf.map3, o.z);
    field = slice.get();
  }
  Box<2> window = field->bounds();
  if (!o.window.empty()) {
    std::vector<double> w;
    std::stringstream ss(o.window);
    for (std::string item; std::getline(ss, item, ',');) w.push_back(std::stod(item));
    if (w.size() != 4 || !(w[2] > w[0]) || !(w[3] > w[1]))
      throw CLI::ValidationError("--window", "'" + o.window + "' is not xmin,ymin,xmax,ymax");
    window.lo << w[0], w[1];
    window.hi << w[2], w[3];
  }
  const double pixels = window.size().prod() / (o.pixelSize * o.pixelSize);
  if (pixels > 1e8)
    throw CLI::ValidationError("--pixel-size", std::to_string(o.pixelSize) + " m gives " +
                                                   std::to_string(pixels) + " pixels (max 1e8)");
  io::RenderOptions ro;
  ro.pixelSize = o.pixelSize;
  Progress progress("render", !o.common.quiet);
  progress.update(0.1, "querying the map");
  io::MapImage image = io::renderOccupancy(*field, window, ro);
  if (!o.points.empty()) {
    const std::string path = resolveInput(o.points, o.common);
    PointSet<2> pts;
    Eigen::VectorXi labels;
    if (io::datasetDimension(path) == 2) {
      auto d = io::loadDataset<2>(path);
      pts = d.points;
      labels = d.labels;
    } else {
      auto d = io::loadDataset<3>(path);
      pts = d.points.leftCols<2>();
      labels = d.labels;
    }
    if (o.maxPoints > 0 && pts.rows() > o.maxPoints) {  // evenly thinned, deterministic
      const Eigen::Index step = (pts.rows() + o.maxPoints - 1) / o.maxPoints;
      PointSet<2> thin((pts.rows() + step - 1) / step, 2);
      Eigen::VectorXi thinLabels(thin.rows());
      for (Eigen::Index i = 0, k = 0; i < pts.rows(); i += step, ++k) {
        thin.row(k) = pts.row(i);
        thinLabels[k] = labels[i];
      }
      pts = thin;
      labels = thinLabels;
    }
    io::drawPoints(image, pts, &labels);
  }
  progress.update(0.9, "writing");
  io::writePng(image.image, o.output);
  progress.finish();
  if (o.common.json)
    printJson({{"output", o.output},
               {"width", image.image.width},
               {"height", image.image.height},
               {"pixel_size", o.pixelSize},
               {"window", {window.lo[0], window.lo[1], window.hi[0], window.hi[1]}}});
  else
    std::cout << "wrote " << o.output << " (" << image.image.width << " x " << image.image.height
              << ")\n";
}

const Register reg("render", [](CLI::App& app) {
  auto o = std::make_shared<RenderCmdOptions>();
  auto* cmd = app.add_subcommand(
      "render",
      "Render a map's occupancy as a PNG raster, one pixel per cell of the window (viridis; 3D\n"
      "maps: a slice at --z). A figure with axes, colour bar and title: python3 -m sfgmp.plot\n"
      "map PNG --window=xmin,ymin,xmax,ymax (the --json output names both).");
  cmd->add_option("MAP", o->map, "Map file (.hmap)")->required();
  cmd->add_option("-o,--output", o->output, "PNG file to write")
      ->required()
      ->check(outputFormat({".png"}));
  cmd->add_option("--pixel-size", o->pixelSize, "Metres per pixel")
      ->default_val(0.05)->check(CLI::PositiveNumber);
  cmd->add_option("--points", o->points, "Overlay the points of a dataset (occupied red, free blue)");
  cmd->add_option("--max-points", o->maxPoints, "At most this many overlay points (0: all)")
      ->default_val(200000);
  cmd->add_option("--window", o->window, "World window xmin,ymin,xmax,ymax (m); default: the map");
  cmd->add_option("--z", o->z, "3D maps: height of the slice (m)")->default_val(0.0);
  cmd->add_flag("--json", o->common.json, "Print one JSON object on stdout");
  addCommonOptions(*cmd, o->common);
  cmd->callback([o] { run(*o); });
});

}  // namespace
}  // namespace sfgmp::cli
