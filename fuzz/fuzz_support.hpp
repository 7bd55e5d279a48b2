#pragma once
/// \file fuzz_support.hpp
/// \brief What every fuzz target shares: the input written to a file for readers that take a
/// path, the memory budget, and the rule that a reader may reject an input with an exception
/// but never crash, hang, or allocate without checking (std::bad_alloc is a finding).

#include "sfgmp/dataset.hpp"
#include "sfgmp/memory_budget.hpp"

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <new>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace sfgmp::fuzz {

/// \brief Budget of every target: far below libFuzzer's -rss_limit_mb (2 GiB), so a size that
/// escaped checkMemory shows up as an out-of-memory finding, not as a slow pass.
constexpr std::uint64_t kBudget = std::uint64_t(256) << 20;

/// \brief Sets the budget once per process (called by every target's first input).
inline void init() {
  static const bool done = [] {
    setMemoryBudget(kBudget);
    return true;
  }();
  (void)done;
}

/// \brief A per-process scratch file name ending in `suffix` (on a RAM disk when there is one,
/// or in $SFGMP_FUZZ_TMP); the file is removed when the process exits.
inline std::string scratchPath(const std::string& suffix) {
  struct Scratch {
    std::string dir = [] {
      if (const char* t = std::getenv("SFGMP_FUZZ_TMP")) return std::string(t);
      return std::string(::access("/dev/shm", W_OK) == 0 ? "/dev/shm" : "/tmp");
    }();
    std::set<std::string> paths;
    ~Scratch() {
      for (const auto& p : paths) std::remove(p.c_str());
    }
  };
  static Scratch scratch;
  const std::string path = scratch.dir + "/sfgmp-fuzz-" + std::to_string(::getpid()) + suffix;
  scratch.paths.insert(path);
  return path;
}

/// \brief Writes the input to scratchPath(suffix) and returns its path: for readers whose API
/// takes a path.
inline std::string writeInput(const std::uint8_t* data, std::size_t size, const char* suffix) {
  const std::string path = scratchPath(suffix);
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) std::abort();
  if (size > 0 && std::fwrite(data, 1, size, f) != size) std::abort();
  std::fclose(f);
  return path;
}

/// \brief Runs `read`: rejected inputs (any std::exception but std::bad_alloc) are fine;
/// std::bad_alloc means a size reached the allocator unchecked, and aborts as a finding.
template <class F>
void expectNoCrash(F&& read) {
  try {
    read();
  } catch (const std::bad_alloc&) {
    std::fputs("finding: std::bad_alloc (a size reached the allocator unchecked)\n", stderr);
    std::abort();
  } catch (const std::exception&) {
  }
}

/// \brief `bytes` with its last 8 bytes replaced by the FNV-1a 64 checksum of the rest, as the
/// .hmap and .hds formats end: a mutated input then reaches the parser's body instead of
/// stopping at the checksum. Inputs shorter than 8 bytes come back as they are.
std::string withValidChecksum(std::string bytes);

/// \brief Aborts with a message when a property a successful read must have does not hold.
inline void require(bool ok, const char* what) {
  if (!ok) {
    std::fprintf(stderr, "finding: %s\n", what);
    std::abort();
  }
}

/// \brief True when `a` and `b` start with the same magic and format version (the first 12
/// bytes of .hmap and .hds files): a file written in the current version must re-encode to
/// itself; an older version's must re-encode to the current one, which then is a fixed point.
inline bool sameFormatVersion(const std::string& a, const std::string& b) {
  return a.size() >= 12 && b.size() >= 12 && a.compare(0, 12, b, 0, 12) == 0;
}

/// \brief What scans read from a log must satisfy: an angle per range; then they become
/// training points (the beams sampled as for fitting) without error.
inline void useScans(const std::vector<LaserScan>& scans) {
  for (const LaserScan& s : scans)
    require(s.ranges.size() == s.angles.size(), "an angle per range");
  scansToPoints(scans, ScanSamplingOptions{});
}

}  // namespace sfgmp::fuzz
