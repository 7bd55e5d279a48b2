/// \file fuzz_carmen.cpp
/// \brief CARMEN logs (io::readCarmenLog, strict and lenient), then the scans to labelled points.

#include "fuzz_support.hpp"

#include "sfgmp/io/carmen.hpp"

#include <sstream>

using namespace sfgmp;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::init();
  const std::string text(reinterpret_cast<const char*>(data), size);
  for (const bool lenient : {false, true}) {
    fuzz::expectNoCrash([&] {
      std::istringstream in(text);
      io::CarmenOptions options;
      options.lenient = lenient;
      const io::CarmenLog log = io::readCarmenLog(in, "fuzz.log", options);
      fuzz::require(log.scans.size() == log.scanLines.size(), "a line number per scan");
      for (const LaserScan& s : log.scans)
        fuzz::require(s.ranges.size() == s.angles.size() && s.maxRange > 0,
                      "a scan has an angle per range and a positive max range");
      const LabelledPoints<2> points = scansToPoints(log.scans, ScanSamplingOptions{});
      fuzz::require(points.points.allFinite(), "finite points");
    });
  }
  return 0;
}
