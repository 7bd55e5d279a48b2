#pragma once
/// \file block_index.hpp
/// \brief A hash from integer block coordinates to storage slots, as voxel-hashing maps use
/// (Niessner et al. 2013, "Real-time 3D reconstruction at scale using voxel hashing").
///
/// Open addressing with linear probing on a power-of-two table kept at most half full; keys are
/// the D block coordinates packed into 64 bits (21 bits per axis). Insert-only: a map never gives
/// space back, so there are no tombstones and a lookup stops at the first empty entry. Lookups
/// are const and may run concurrently with each other; insert() must run alone.

#include "sfgmp/types.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <vector>

namespace sfgmp {

/// \brief Block coordinates -> slot (0, 1, 2, ... in insertion order).
template <int D>
class BlockIndex {
 public:
  /// \brief Integer coordinates of a block.
  using Coords = Eigen::Matrix<int, D, 1>;
  /// \brief Block coordinates lie in [-kLimit, kLimit) on every axis.
  static constexpr int kLimit = 1 << 20;

  /// \brief True when every coordinate of `b` lies in [-kLimit, kLimit).
  static bool inRange(const Coords& b) {
    for (int i = 0; i < D; ++i)
      if (b[i] < -kLimit || b[i] >= kLimit) return false;
    return true;
  }

  /// \brief The 64-bit key of in-range coordinates.
  static std::uint64_t pack(const Coords& b) {
    std::uint64_t k = 0;
    for (int i = 0; i < D; ++i)
      k |= static_cast<std::uint64_t>(b[i] + kLimit) << (kBits * i);
    return k;
  }

  /// \brief The coordinates of a key made by pack().
  static Coords unpack(std::uint64_t k) {
    Coords b;
    for (int i = 0; i < D; ++i)
      b[i] = static_cast<int>((k >> (kBits * i)) & ((std::uint64_t{1} << kBits) - 1)) - kLimit;
    return b;
  }

  /// \brief Morton (Z-order) code of a key: sorting blocks by it keeps neighbours close in
  /// memory.
  static std::uint64_t morton(std::uint64_t k) {
    std::uint64_t m = 0;
    for (int bit = 0; bit < kBits; ++bit)
      for (int i = 0; i < D; ++i)
        m |= ((k >> (kBits * i + bit)) & 1u) << (D * bit + i);
    return m;
  }

  /// \brief Number of keys stored.
  std::size_t size() const { return size_; }

  /// \brief The slot of `key`, -1 when absent.
  int find(std::uint64_t key) const {
    if (size_ == 0) return -1;
    std::size_t h = bucket(key);
    while (true) {
      const Entry& e = table_[h];
      if (e.key == key) return e.slot;
      if (e.key == kEmpty) return -1;
      h = (h + 1) & mask_;
    }
  }

  /// \brief Stores key -> slot; returns false (and changes nothing) when the key is present.
  bool insert(std::uint64_t key, int slot) {
    if (2 * (size_ + 1) > table_.size()) rehash(table_.empty() ? 64 : 2 * table_.size());
    std::size_t h = bucket(key);
    while (table_[h].key != kEmpty) {
      if (table_[h].key == key) return false;
      h = (h + 1) & mask_;
    }
    table_[h] = Entry{key, slot};
    ++size_;
    return true;
  }

  /// \brief Makes room for n keys without rehashing.
  void reserve(std::size_t n) {
    std::size_t cap = table_.empty() ? 64 : table_.size();
    while (cap < 2 * n) cap *= 2;
    if (cap > table_.size()) rehash(cap);
  }

  /// \brief Bytes held by the table.
  std::size_t memoryBytes() const { return table_.capacity() * sizeof(Entry); }

 private:
  static constexpr int kBits = 21;
  static constexpr std::uint64_t kEmpty = ~std::uint64_t{0};  // no packed key has bit 63 set
  struct Entry {
    std::uint64_t key = kEmpty;
    int slot = -1;
  };

  std::size_t bucket(std::uint64_t key) const {
    return static_cast<std::size_t>((key * 0x9e3779b97f4a7c15ULL) >> shift_);  // Fibonacci
  }

  void rehash(std::size_t capacity) {
    std::vector<Entry> old;
    old.swap(table_);
    table_.assign(capacity, Entry{});
    mask_ = capacity - 1;
    shift_ = 64;
    for (std::size_t c = capacity; c > 1; c >>= 1) --shift_;
    for (const Entry& e : old) {
      if (e.key == kEmpty) continue;
      std::size_t h = bucket(e.key);
      while (table_[h].key != kEmpty) h = (h + 1) & mask_;
      table_[h] = e;
    }
  }

  std::vector<Entry> table_;
  std::size_t mask_ = 0;
  int shift_ = 64;
  std::size_t size_ = 0;
};

}  // namespace sfgmp
