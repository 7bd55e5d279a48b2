/// \file fuzz_checksum.cpp
/// \brief fuzz::withValidChecksum, on io's own checksum (sfgmp/io/binary.hpp).

#include "fuzz_support.hpp"

#include "sfgmp/io/binary.hpp"

#include <cstring>

namespace sfgmp::fuzz {

std::string withValidChecksum(std::string bytes) {
  if (bytes.size() < 8) return bytes;
  const std::uint64_t sum = io::fnv1a64(bytes.data(), bytes.size() - 8);
  for (int i = 0; i < 8; ++i)
    bytes[bytes.size() - 8 + static_cast<std::size_t>(i)] = static_cast<char>((sum >> (8 * i)) & 0xff);
  return bytes;
}

}  // namespace sfgmp::fuzz
