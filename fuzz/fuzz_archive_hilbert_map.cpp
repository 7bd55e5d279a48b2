/// \file fuzz_archive_hilbert_map.cpp
/// \brief CHilbertMap deserialisation from an MRPT archive (CArchive::ReadObject into a map); a
/// map that reads answers queries in [0, 1] and serialises to an archive that reads back to the
/// same weights.

#include "fuzz_support.hpp"

#include "sfgmp/mrpt/CHilbertMap.h"

#include <mrpt/io/CMemoryStream.h>
#include <mrpt/serialization/CArchive.h>

using namespace sfgmp;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::init();
  fuzz::expectNoCrash([&] {
    ::mrpt::io::CMemoryStream in;
    in.assignMemoryNotOwn(data, size);
    auto archive = ::mrpt::serialization::archiveFrom(in);
    mrpt::CHilbertMap map;
    archive.ReadObject(&map);
    const Box<2> b = map.hilbertMap().bounds();
    const double p = map.occupancy(0.5 * (b.lo.x() + b.hi.x()), 0.5 * (b.lo.y() + b.hi.y()));
    fuzz::require(p >= 0 && p <= 1, "occupancy in [0, 1]");
    ::mrpt::io::CMemoryStream out;
    auto writer = ::mrpt::serialization::archiveFrom(out);
    writer << map;
    out.Seek(0);
    mrpt::CHilbertMap again;
    writer.ReadObject(&again);
    fuzz::require(again.hilbertMap().weights() == map.hilbertMap().weights(),
                  "an archive round trip keeps the weights");
  });
  return 0;
}
