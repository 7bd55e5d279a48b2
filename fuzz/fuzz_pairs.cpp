/// \file fuzz_pairs.cpp
/// \brief Start-goal pairs CSV files (io::readPairs), 2D and 3D; what loads writes
/// back and reads to the same pairs.

#include "fuzz_support.hpp"

#include "sfgmp/io/csv.hpp"

using namespace sfgmp;

template <int D>
void readBack(const std::string& path) {
  fuzz::expectNoCrash([&] {
    const auto pairs = io::readPairs<D>(path);
    const std::string again = fuzz::scratchPath(".again.csv");
    io::writePairs<D>(pairs, again);
    const auto back = io::readPairs<D>(again);
    fuzz::require(back.size() == pairs.size(), "pairs round trip keeps the count");
    for (std::size_t i = 0; i < pairs.size(); ++i)
      fuzz::require(back[i].start == pairs[i].start && back[i].goal == pairs[i].goal,
                    "pairs round trip is exact");
  });
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::init();
  const std::string path = fuzz::writeInput(data, size, ".pairs.csv");
  readBack<2>(path);
  readBack<3>(path);
  return 0;
}
