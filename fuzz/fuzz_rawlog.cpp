/// \file fuzz_rawlog.cpp
/// \brief MRPT rawlogs, gzip-compressed or plain, both formats (sfgmp::mrpt::readRawlogScans).

#include "fuzz_support.hpp"

#include "sfgmp/mrpt/rawlog.hpp"

using namespace sfgmp;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::init();
  const std::string path = fuzz::writeInput(data, size, ".rawlog");
  fuzz::expectNoCrash([&] {
    fuzz::useScans(sfgmp::mrpt::readRawlogScans(path));
  });
  return 0;
}
