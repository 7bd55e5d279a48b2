/// \file fuzz_polyline.cpp
/// \brief Polyline CSV files (io::readPolyline: `sfgmp plan --init`), 2D and 3D; what reads
/// writes back (10 significant digits) and reads to the same vertices within that precision.

#include "fuzz_support.hpp"

#include "sfgmp/io/csv.hpp"

#include <cmath>

using namespace sfgmp;

template <int D>
void readBack(const std::string& path) {
  fuzz::expectNoCrash([&] {
    const PointSet<D> line = io::readPolyline<D>(path);
    const std::string again = fuzz::scratchPath(".again.csv");
    io::writePolyline<D>(line, again);
    const PointSet<D> back = io::readPolyline<D>(again);
    fuzz::require(back.rows() == line.rows(), "polyline round trip keeps the vertices");
    for (Eigen::Index i = 0; i < line.rows(); ++i)
      for (int d = 0; d < D; ++d)
        fuzz::require(std::abs(back(i, d) - line(i, d)) <= 1e-9 * std::abs(line(i, d)),
                      "polyline round trip keeps 10 significant digits");
  });
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::init();
  const std::string path = fuzz::writeInput(data, size, ".polyline.csv");
  readBack<2>(path);
  readBack<3>(path);
  return 0;
}
