/// \file fuzz_map.cpp
/// \brief Hilbert map files (.hmap bytes, io::decodeMap: what io::loadMap and the MRPT archive
/// read); a map that decodes answers queries with probabilities in [0, 1] and finite gradients,
/// and encodes to the same bytes (an older format version: to a fixed point of the current one).

#include "fuzz_support.hpp"

#include "sfgmp/io/map_file.hpp"

using namespace sfgmp;

template <int D>
void check(const HilbertMap<D>& map, const std::string& input) {
  const Box<D> b = map.bounds();
  for (double t : {0.0, 0.37, 0.5, 1.0}) {
    const Vec<D> x = b.lo + t * (b.hi - b.lo);
    Vec<D> g;
    const double p = map.occupancy(x, g);
    fuzz::require(p >= 0 && p <= 1, "occupancy in [0, 1]");
    fuzz::require(g.allFinite(), "finite occupancy gradient");
  }
  const std::string again = io::encodeMap(map);
  if (fuzz::sameFormatVersion(again, input)) {
    fuzz::require(again == input, "a decoded .hmap encodes to the same bytes");
  } else {  // an older version: decoded and encoded again, the current version is a fixed point
    const io::MapFile file = io::decodeMap(again, "fuzz.again.hmap");
    const std::string twice = D == 2 ? io::encodeMap(*file.map2) : io::encodeMap(*file.map3);
    fuzz::require(twice == again, "an older .hmap re-encodes to a fixed point");
  }
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::init();
  const std::string raw(reinterpret_cast<const char*>(data), size);
  // As mutated (the checksum rejects almost all), then re-signed (the body parser sees them).
  for (const std::string& input : {raw, fuzz::withValidChecksum(raw)}) {
    fuzz::expectNoCrash([&] {
      const io::MapFile file = io::decodeMap(input, "fuzz.hmap");
      if (file.map2) check(*file.map2, input);
      if (file.map3) check(*file.map3, input);
    });
  }
  return 0;
}
