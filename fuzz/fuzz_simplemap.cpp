/// \file fuzz_simplemap.cpp
/// \brief MRPT simple maps (CSimpleMap), gzip-compressed or plain
/// (sfgmp::mrpt::readSimplemapScans), then the scans as training points.

#include "fuzz_support.hpp"

#include "sfgmp/mrpt/rawlog.hpp"

using namespace sfgmp;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::init();
  const std::string path = fuzz::writeInput(data, size, ".simplemap");
  fuzz::expectNoCrash([&] {
    fuzz::useScans(sfgmp::mrpt::readSimplemapScans(path));
  });
  return 0;
}
