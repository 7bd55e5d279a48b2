#pragma once
/// \file binary.hpp
/// \brief Binary file helpers: little-endian encoding, a bounds-checked reader and the FNV-1a 64
/// checksum, shared by the map and dataset file formats and by the plugins' readers (OctoMap
/// scan graphs): every read of a binary file goes through ByteReader.

#include <cmath>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <string_view>

namespace sfgmp::io {

/// \brief FNV-1a 64-bit hash of `size` bytes, continuing from `hash`.
inline std::uint64_t fnv1a64(const void* data, std::size_t size,
                             std::uint64_t hash = 0xcbf29ce484222325ULL) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < size; ++i) {
    hash ^= p[i];
    hash *= 0x100000001b3ULL;
  }
  return hash;
}

/// \brief Appends little-endian values to a byte string.
class ByteWriter {
 public:
  /// \brief The bytes written so far.
  std::string& bytes() { return bytes_; }
  /// \brief Reserves room for n more bytes.
  void reserve(std::size_t n) { bytes_.reserve(bytes_.size() + n); }
  /// \brief Raw bytes.
  void raw(const void* data, std::size_t size) {
    bytes_.append(static_cast<const char*>(data), size);
  }
  /// \brief An unsigned integer of `Bytes` bytes, least significant first.
  template <int Bytes>
  void unsignedLE(std::uint64_t v) {
    char b[Bytes];
    for (int i = 0; i < Bytes; ++i) b[i] = static_cast<char>((v >> (8 * i)) & 0xff);
    bytes_.append(b, Bytes);
  }
  void u8(std::uint8_t v) { unsignedLE<1>(v); }
  void i8(std::int8_t v) { unsignedLE<1>(static_cast<std::uint8_t>(v)); }
  void u32(std::uint32_t v) { unsignedLE<4>(v); }
  void i32(std::int32_t v) { unsignedLE<4>(static_cast<std::uint32_t>(v)); }
  void u64(std::uint64_t v) { unsignedLE<8>(v); }
  void i64(std::int64_t v) { unsignedLE<8>(static_cast<std::uint64_t>(v)); }
  /// \brief An IEEE-754 binary64 value (bit pattern, little-endian).
  void f64(double v) {
    std::uint64_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    u64(bits);
  }

 private:
  std::string bytes_;
};

/// \brief Reads little-endian values from a byte range; every read is bounds-checked and a
/// short read throws std::runtime_error naming the file, the offset and what was being read.
class ByteReader {
 public:
  ByteReader(std::string_view bytes, std::string name) : bytes_(bytes), name_(std::move(name)) {}

  /// \brief Bytes not read yet.
  std::size_t remaining() const { return bytes_.size() - pos_; }
  /// \brief Current offset from the start.
  std::size_t offset() const { return pos_; }
  /// \brief The name used in messages.
  const std::string& name() const { return name_; }

  /// \brief Throws when fewer than n bytes remain.
  void need(std::size_t n, const char* what) const {
    if (n > remaining())
      fail(std::string("file is truncated: ") + what + " needs " + std::to_string(n) +
           " bytes at offset " + std::to_string(pos_) + ", only " + std::to_string(remaining()) +
           " left");
  }
  /// \brief Throws std::runtime_error "NAME: what".
  [[noreturn]] void fail(const std::string& what) const {
    throw std::runtime_error(name_ + ": " + what);
  }

  void raw(void* out, std::size_t size, const char* what) {
    need(size, what);
    std::memcpy(out, bytes_.data() + pos_, size);
    pos_ += size;
  }
  /// \brief Skips n bytes (they must be there).
  void skip(std::size_t n, const char* what) {
    need(n, what);
    pos_ += n;
  }
  template <int Bytes>
  std::uint64_t unsignedLE(const char* what) {
    need(Bytes, what);
    std::uint64_t v = 0;
    for (int i = 0; i < Bytes; ++i)
      v |= static_cast<std::uint64_t>(static_cast<unsigned char>(bytes_[pos_ + i])) << (8 * i);
    pos_ += Bytes;
    return v;
  }
  std::uint8_t u8(const char* what) { return static_cast<std::uint8_t>(unsignedLE<1>(what)); }
  std::int8_t i8(const char* what) { return static_cast<std::int8_t>(unsignedLE<1>(what)); }
  std::uint32_t u32(const char* what) { return static_cast<std::uint32_t>(unsignedLE<4>(what)); }
  std::int32_t i32(const char* what) { return static_cast<std::int32_t>(unsignedLE<4>(what)); }
  std::uint64_t u64(const char* what) { return unsignedLE<8>(what); }
  std::int64_t i64(const char* what) { return static_cast<std::int64_t>(unsignedLE<8>(what)); }
  double f64(const char* what) {
    const std::uint64_t bits = u64(what);
    double v;
    std::memcpy(&v, &bits, sizeof v);
    return v;
  }
  /// \brief An IEEE-754 binary32 value (bit pattern, little-endian).
  float f32(const char* what) {
    const auto bits = static_cast<std::uint32_t>(unsignedLE<4>(what));
    float v;
    std::memcpy(&v, &bits, sizeof v);
    return v;
  }
  /// \brief A binary64 value that must be finite.
  double finite(const char* what) {
    const std::size_t at = pos_;
    const double v = f64(what);
    if (!std::isfinite(v))
      fail(std::string(what) + " at offset " + std::to_string(at) + " is not a finite number");
    return v;
  }
  /// \brief A count of items of `itemBytes` bytes each, checked against the bytes left
  /// (so nothing is ever allocated from a garbage size).
  std::uint64_t count(const char* what, std::uint64_t itemBytes, std::uint64_t maxCount) {
    const std::size_t at = pos_;
    const std::uint64_t n = u64(what);
    if (n > maxCount)
      fail(std::string(what) + " " + std::to_string(n) + " at offset " + std::to_string(at) +
           " is larger than the limit " + std::to_string(maxCount) + " (corrupt file?)");
    if (itemBytes > 0 && n > remaining() / itemBytes)
      fail(std::string(what) + " " + std::to_string(n) + " at offset " + std::to_string(at) +
           " needs " + std::to_string(n) + " x " + std::to_string(itemBytes) + " bytes but only " +
           std::to_string(remaining()) + " are left (truncated or corrupt file)");
    return n;
  }

 private:
  std::string_view bytes_;
  std::string name_;
  std::size_t pos_ = 0;
};

}  // namespace sfgmp::io
