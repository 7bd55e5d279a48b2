/// \file fuzz_octomap_tree.cpp
/// \brief OctoMap trees (.bt binary, .ot full format; octomap::octomapToPoints / octomapInfo).

#include "fuzz_support.hpp"

#include "sfgmp/octomap/import.hpp"

using namespace sfgmp;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::init();
  const std::string path = fuzz::writeInput(data, size, ".bt");
  fuzz::expectNoCrash([&] {
    const octomap::OctomapInfo info = octomap::octomapInfo(path);
    fuzz::require(info.resolution > 0 && info.nodes >= 0, "a positive resolution");
  });
  fuzz::expectNoCrash([&] {
    octomap::OctomapImportOptions options;
    options.maxPoints = 20000;
    // The expansion of pruned leaves is bounded by maxCandidates (200 million voxels by
    // default, about a second of sampling in Release): legitimate work, but 15 s and more per
    // input under ASan and coverage, where libFuzzer calls it a hang. 2 million keeps every input
    // within the time limit; the limit's own error path is fuzzed the same way.
    options.maxCandidates = 2'000'000;
    const LabelledPoints<3> points = octomap::octomapToPoints(path, options);
    fuzz::require(points.size() <= 20000 && points.points.allFinite(),
                  "at most maxPoints finite points");
  });
  return 0;
}
