#pragma once
/// \file map_file.hpp
/// \brief The Hilbert map file (.hmap): versioned, checksummed binary; written atomically.

#include "sfgmp/hilbert_map.hpp"

#include <memory>
#include <string>
#include <string_view>

namespace sfgmp::io {

/// \brief A map read from a file: exactly one of map2 / map3 is set, as `dimension` says.
struct MapFile {
  int dimension = 0;                       ///< 2 or 3
  std::unique_ptr<HilbertMap<2>> map2;     ///< set when dimension == 2
  std::unique_ptr<HilbertMap<3>> map3;     ///< set when dimension == 3
};

/// \brief The bytes of the .hmap file of `map`: what saveMap writes, and what the MRPT plugin's
/// archives embed (one format, one encoder).
template <int D>
std::string encodeMap(const HilbertMap<D>& map);

/// \brief Decodes the bytes of an .hmap file (as loadMap does); `name` stands for their source
/// (a path, "MRPT archive") in messages. Throws std::runtime_error naming it and what is wrong.
MapFile decodeMap(std::string_view bytes, const std::string& name);

/// \brief decodeMap, requiring dimension D (throws naming `name` otherwise).
template <int D>
HilbertMap<D> decodeMapAs(std::string_view bytes, const std::string& name);

/// \brief Writes `map` to `path` (temporary file in the same folder, then rename).
/// Throws std::runtime_error naming the path on I/O failure.
template <int D>
void saveMap(const HilbertMap<D>& map, const std::string& path);

/// \brief Reads a map written by saveMap. A missing, truncated, corrupt (checksum), foreign or
/// newer-version file throws std::runtime_error naming the path and what is wrong; sizes read
/// from the file are checked against the file size before anything is allocated.
MapFile loadMap(const std::string& path);

/// \brief loadMap, requiring dimension D (throws naming the path otherwise).
template <int D>
HilbertMap<D> loadMapAs(const std::string& path);

}  // namespace sfgmp::io
