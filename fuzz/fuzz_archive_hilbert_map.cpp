/// \file fuzz_archive_hilbert_map.cpp
/// \brief CHilbertMap deserialisation from an MRPT archive (CArchive::ReadObject into a map); a
/// map that reads answers queries in [0, 1] and serialises to an archive that reads back to the
/// same weights.

#include "fuzz_support.hpp"

#include "sfgmp/mrpt/CHilbertMap.h"

#include <mrpt/io/CMemoryStream.h>
#include <mrpt/serialization/CArchive.h>

using namespace sfgmp;

// The archive with its embedded .hmap bytes (a u64 length, then "SFGMPMAP"...) re-signed, so
// that mutations inside them reach the map decoder rather than stop at its checksum.
std::string withValidMapChecksum(std::string bytes) {
  const std::size_t at = bytes.find("SFGMPMAP");
  if (at == std::string::npos || at < 8) return bytes;
  std::uint64_t n = 0;
  for (int i = 7; i >= 0; --i)
    n = (n << 8) | static_cast<unsigned char>(bytes[at - 8 + static_cast<std::size_t>(i)]);
  if (n > bytes.size() - at) return bytes;
  const std::size_t len = static_cast<std::size_t>(n);
  return bytes.replace(at, len, fuzz::withValidChecksum(bytes.substr(at, len)));
}

void readArchive(const std::string& bytes) {
  fuzz::expectNoCrash([&] {
    ::mrpt::io::CMemoryStream in;
    in.assignMemoryNotOwn(bytes.data(), bytes.size());
    auto archive = ::mrpt::serialization::archiveFrom(in);
    sfgmp::mrpt::CHilbertMap map;
    archive.ReadObject(&map);
    const Box<2> b = map.hilbertMap().bounds();
    const double p = map.occupancy(0.5 * (b.lo.x() + b.hi.x()), 0.5 * (b.lo.y() + b.hi.y()));
    fuzz::require(p >= 0 && p <= 1, "occupancy in [0, 1]");
    ::mrpt::io::CMemoryStream out;
    auto writer = ::mrpt::serialization::archiveFrom(out);
    writer << map;
    out.Seek(0);
    sfgmp::mrpt::CHilbertMap again;
    writer.ReadObject(&again);
    fuzz::require(again.hilbertMap().weights() == map.hilbertMap().weights(),
                  "an archive round trip keeps the weights");
  });
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::init();
  const std::string raw(reinterpret_cast<const char*>(data), size);
  readArchive(raw);
  readArchive(withValidMapChecksum(raw));
  return 0;
}
