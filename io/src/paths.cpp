/// \file paths.cpp
/// \brief The dataset directory (see paths.hpp).

#include "sfgmp/io/paths.hpp"

#include <cstdlib>
#include <filesystem>

#ifndef SFGMP_SOURCE_DIR
#define SFGMP_SOURCE_DIR "."
#endif

namespace sfgmp::io {

std::string dataDir(const std::string& explicitDir) {
  namespace fs = std::filesystem;
  if (!explicitDir.empty()) return explicitDir;
  if (const char* env = std::getenv("SFGMP_DATA"); env != nullptr && *env != '\0') return env;
  std::error_code ec;
  const fs::path besideSource = fs::path(SFGMP_SOURCE_DIR) / ".." / "shared" / "datasets";
  if (fs::is_directory(besideSource, ec)) return fs::weakly_canonical(besideSource, ec).string();
  return (fs::current_path(ec) / ".." / "shared" / "datasets").lexically_normal().string();
}

}  // namespace sfgmp::io
