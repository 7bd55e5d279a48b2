/// \file fuzz_map.cpp
/// \brief Hilbert map files (.hmap, io::loadMap); a map that loads answers queries with
/// probabilities in [0, 1] and finite gradients, and saves to the same bytes.

#include "fuzz_support.hpp"

#include "sfgmp/io/atomic_file.hpp"
#include "sfgmp/io/map_file.hpp"

using namespace sfgmp;

template <int D>
void check(const HilbertMap<D>& map, const std::string& path, const std::string& input) {
  const Box<D> b = map.bounds();
  for (double t : {0.0, 0.37, 0.5, 1.0}) {
    const Vec<D> x = b.lo + t * (b.hi - b.lo);
    Vec<D> g;
    const double p = map.occupancy(x, g);
    fuzz::require(p >= 0 && p <= 1, "occupancy in [0, 1]");
    fuzz::require(g.allFinite(), "finite occupancy gradient");
  }
  const std::string again = path + ".again.hmap";
  io::saveMap(map, again);
  fuzz::require(io::readFile(again) == input, "a loaded .hmap saves to the same bytes");
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::init();
  const std::string path = fuzz::writeInput(data, size, ".hmap");
  const std::string input(reinterpret_cast<const char*>(data), size);
  fuzz::expectNoCrash([&] {
    const io::MapFile file = io::loadMap(path);
    if (file.map2) check(*file.map2, path, input);
    if (file.map3) check(*file.map3, path, input);
  });
  return 0;
}
