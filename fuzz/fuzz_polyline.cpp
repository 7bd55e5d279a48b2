/// \file fuzz_polyline.cpp
/// \brief Polyline CSV files (io::readPolyline: `sfgmp plan --init`), 2D and 3D; what reads
/// writes back and reads to the same vertices.

#include "fuzz_support.hpp"

#include "sfgmp/io/polyline.hpp"

#include <sstream>

using namespace sfgmp;

template <int D>
void readBack(const std::string& text) {
  fuzz::expectNoCrash([&] {
    std::istringstream in(text);
    const PointSet<D> path = io::readPolyline<D>(in, "fuzz.csv");
    std::ostringstream out;
    io::writePolyline<D>(path, out);
    std::istringstream back(out.str());
    fuzz::require(io::readPolyline<D>(back, "again.csv") == path, "polyline round trip is exact");
  });
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::init();
  const std::string text(reinterpret_cast<const char*>(data), size);
  readBack<2>(text);
  readBack<3>(text);
  return 0;
}
