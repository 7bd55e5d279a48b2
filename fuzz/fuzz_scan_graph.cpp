/// \file fuzz_scan_graph.cpp
/// \brief OctoMap scan graphs (.graph; octomap::scanGraphToPoints).

#include "fuzz_support.hpp"

#include "sfgmp/octomap/import.hpp"

using namespace sfgmp;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::init();
  const std::string path = fuzz::writeInput(data, size, ".graph");
  fuzz::expectNoCrash([&] {
    const LabelledPoints<3> points = octomap::scanGraphToPoints(path);
    fuzz::require(points.points.allFinite(), "finite points");
  });
  return 0;
}
