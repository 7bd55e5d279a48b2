/// \file CHilbertMap_io.cpp
/// \brief sfgmp::mrpt::CHilbertMap in MRPT archives and as files.
///
/// Archive version 2: the map is the bytes of its .hmap file (sfgmp::io::encodeMap, checksummed,
/// so this file restates nothing of the map format), then the scans inserted so far, the
/// plugin's options as .ini text (sections insertOpts, likelihoodOpts, renderOpts, written and
/// read by the options' own save / load, so a field added to them needs no new archive version)
/// and MRPT's generic map parameters. Version 1 is the same but for two likelihoodOpts keys
/// (occupiedThreshold and searchStep were the boundary's, now boundary.occupiedThreshold and
/// boundary.step); version 0 (the map's fields written one by one) is no longer read.

#include "CHilbertMap_internal.hpp"
#include "sfgmp/io/map_file.hpp"
#include "sfgmp/io/render.hpp"
#include "sfgmp/memory_budget.hpp"
#include "sfgmp/mrpt/CHilbertMap.h"

#include <mrpt/config/CConfigFileMemory.h>
#include <mrpt/serialization/CArchive.h>

#include <algorithm>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>

namespace sfgmp::mrpt {
namespace {

constexpr const char* kArchive = "CHilbertMap in an MRPT archive";
constexpr const char* kInsertSection = "insertOpts";
constexpr const char* kLikelihoodSection = "likelihoodOpts";
constexpr const char* kRenderSection = "renderOpts";

void writeBytes(::mrpt::serialization::CArchive& out, std::string_view bytes) {
  out << static_cast<std::uint64_t>(bytes.size());
  if (!bytes.empty()) out.WriteBuffer(bytes.data(), bytes.size());
}

// A length-prefixed byte string. The length is checked against the memory budget, and the bytes
// are read in chunks, so a corrupt length meets the end of the stream long before that much is
// allocated.
std::string readBytes(::mrpt::serialization::CArchive& in, const char* what) {
  std::uint64_t n = 0;
  in >> n;
  checkMemory(static_cast<double>(n), 1.0, std::string(kArchive) + ": " + what);
  constexpr std::uint64_t kChunk = std::uint64_t(1) << 20;
  std::string bytes;
  while (bytes.size() < n) {
    const std::size_t at = bytes.size();
    const auto k = static_cast<std::size_t>(std::min<std::uint64_t>(kChunk, n - at));
    bytes.resize(at + k);
    if (in.ReadBuffer(&bytes[at], k) != k)
      throw std::runtime_error(std::string(kArchive) + ": truncated in the " + what);
  }
  return bytes;
}

[[noreturn]] void corrupt(const std::string& what) {
  throw std::runtime_error(std::string(kArchive) + ": corrupt archive: " + what);
}

}  // namespace

uint8_t CHilbertMap::serializeGetVersion() const { return 2; }

void CHilbertMap::serializeTo(mrpt::serialization::CArchive& out) const {
  writeBytes(out, sfgmp::io::encodeMap(map_));
  out << static_cast<int64_t>(insertedScans_);
  ::mrpt::config::CConfigFileMemory options;
  insertionOptions.saveToConfigFile(options, kInsertSection);
  likelihoodOptions.saveToConfigFile(options, kLikelihoodSection);
  renderOptions.saveToConfigFile(options, kRenderSection);
  writeBytes(out, options.getContent());
  out << genericMapParams;
}

void CHilbertMap::serializeFrom(mrpt::serialization::CArchive& in, uint8_t version) {
  if (version == 0)
    throw std::runtime_error(std::string(kArchive) +
                             ": archive version 0 (written before the map was stored as its "
                             ".hmap bytes) is no longer read; rebuild or re-save the map");
  if (version != 1 && version != 2) MRPT_THROW_UNKNOWN_SERIALIZATION_VERSION(version);
  HilbertMap<2> map = sfgmp::io::decodeMapAs<2>(readBytes(in, "map bytes"), kArchive);
  int64_t inserted = 0;
  in >> inserted;
  if (inserted < 0) corrupt("negative count of inserted scans " + std::to_string(inserted));
  ::mrpt::config::CConfigFileMemory options(readBytes(in, "options"));
  if (version == 1) {
    // Its occupiedThreshold and searchStep were the boundary's; the sensor model had no keys.
    const std::string s = kLikelihoodSection;
    options.write(s, "boundary.occupiedThreshold", options.read_string(s, "occupiedThreshold", ""));
    options.write(s, "boundary.step", options.read_string(s, "searchStep", ""));
    options.write(s, "occupiedThreshold", toText(ScanLikelihoodOptions{}.occupiedThreshold));
  }
  TInsertionOptions io;
  TLikelihoodOptions lo;
  TRenderOptions ro;
  try {
    io.loadFromConfigFile(options, kInsertSection);
    lo.loadFromConfigFile(options, kLikelihoodSection);
    ro.loadFromConfigFile(options, kRenderSection);
  } catch (const InvalidArgument& e) {
    corrupt(e.what());
  }
  mrpt::maps::TMapGenericParams generic;
  in >> generic;
  // Commit only once everything has been read and checked.
  map_ = std::move(map);
  mapChanged();
  insertedScans_ = inserted;
  insertionOptions = io;
  likelihoodOptions = lo;
  renderOptions = ro;
  genericMapParams = generic;
}

void CHilbertMap::saveMetricMapRepresentationToFile(const std::string& prefix) const {
  renderOptions.validate();
  sfgmp::io::RenderOptions ro;
  ro.pixelSize =
      detail::effectivePixel(map_.bounds(), renderOptions.pixelSize, renderOptions.maxPixels);
  const auto picture = sfgmp::io::renderOccupancy(map_, map_.bounds(), ro);
  sfgmp::io::writePng(picture.image, prefix + ".png");
  sfgmp::io::saveMap(map_, prefix + ".hmap");
}

}  // namespace sfgmp::mrpt
