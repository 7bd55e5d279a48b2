#pragma once
/// \file test_support.hpp
/// \brief Helpers shared by the io and octomap test suites: temporary folders, the dataset
/// folder, byte-level file manipulation, the message of an error.

#include "sfgmp/io/paths.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>

namespace sfgmp::test {

namespace fs = std::filesystem;

/// \brief A fresh folder under the system temporary folder, removed with its contents.
class TempDir {
 public:
  TempDir() {
    std::string pattern = (fs::temp_directory_path() / "sfgmp-test-XXXXXX").string();
    if (::mkdtemp(pattern.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
    path_ = pattern;
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  /// \brief `name` inside the folder.
  std::string file(const std::string& name) const { return (path_ / name).string(); }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

/// \brief The shared dataset folder as every tool finds it (io::dataDir); empty when it does not
/// exist.
inline std::string datasetDir() {
  const std::string dir = io::dataDir();
  return fs::is_directory(dir) ? dir : std::string();
}

/// \brief A file of the dataset folder, or empty when it is absent.
inline std::string datasetFile(const std::string& relative) {
  const std::string dir = datasetDir();
  if (dir.empty()) return {};
  const fs::path p = fs::path(dir) / relative;
  return fs::is_regular_file(p) ? p.string() : std::string();
}

/// \brief The what() of the exception `f` throws; "" when it throws none.
inline std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

inline std::string readBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

inline void writeBytes(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out) throw std::runtime_error("cannot write test file " + path);
}

/// \brief FNV-1a 64, as the sfgmp file formats use (an independent copy for the tests).
inline std::uint64_t fnv1a64(const std::string& bytes, std::size_t n) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (std::size_t i = 0; i < n; ++i) {
    h ^= static_cast<unsigned char>(bytes[i]);
    h *= 0x100000001b3ULL;
  }
  return h;
}

/// \brief Rewrites the trailing 8-byte little-endian FNV-1a checksum so that it matches.
inline void fixChecksum(std::string& bytes) {
  const std::uint64_t h = fnv1a64(bytes, bytes.size() - 8);
  for (int i = 0; i < 8; ++i)
    bytes[bytes.size() - 8 + static_cast<std::size_t>(i)] =
        static_cast<char>((h >> (8 * i)) & 0xff);
}

/// \brief Offsets at which to cut a file of `size` bytes: every `step` bytes and the last few.
inline std::vector<std::size_t> cutPoints(std::size_t size, std::size_t step) {
  std::vector<std::size_t> cuts;
  for (std::size_t n = 0; n < size; n += step) cuts.push_back(n);
  for (std::size_t k = 1; k <= 9 && k <= size; ++k) cuts.push_back(size - k);
  return cuts;
}

}  // namespace sfgmp::test
