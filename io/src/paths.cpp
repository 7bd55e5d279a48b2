/// \file paths.cpp
/// \brief The dataset directory (see paths.hpp).

#include "sfgmp/io/paths.hpp"

#include <algorithm>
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

std::vector<std::string> inputCandidates(const std::string& path, const std::string& explicitDir) {
  namespace fs = std::filesystem;
  std::vector<std::string> out{path};
  if (path.empty() || !fs::path(path).is_relative()) return out;
  auto add = [&](const fs::path& p) {
    const std::string s = p.lexically_normal().string();
    if (std::find(out.begin(), out.end(), s) == out.end()) out.push_back(s);
  };
  add(fs::path(dataDir(explicitDir)) / path);
  std::error_code ec;
  if (fs::is_directory(SFGMP_SOURCE_DIR, ec)) add(fs::path(SFGMP_SOURCE_DIR) / path);
  return out;
}

std::string resolveInput(const std::string& path, const std::string& explicitDir) {
  namespace fs = std::filesystem;
  const std::vector<std::string> tried = inputCandidates(path, explicitDir);
  std::error_code ec;
  for (const std::string& candidate : tried)
    if (fs::exists(candidate, ec)) return candidate;
  throw InputNotFound(path, tried);
}

namespace {

std::string triedText(const std::string& path, const std::vector<std::string>& tried) {
  namespace fs = std::filesystem;
  std::error_code ec;
  std::string s = "input '" + path + "' not found; looked for ";
  for (std::size_t i = 0; i < tried.size(); ++i) {
    s += (i == 0 ? "" : i + 1 == tried.size() ? " and " : ", ") + tried[i];
    if (i == 0 && fs::path(path).is_relative())
      s += " (in the working directory " + fs::current_path(ec).string() + ")";
  }
  if (tried.size() > 1) s += " (the dataset folder is --data-dir, else $SFGMP_DATA, else " +
                             std::string("../shared/datasets beside the project)");
  return s;
}

}  // namespace

InputNotFound::InputNotFound(const std::string& path, const std::vector<std::string>& tried)
    : std::runtime_error(triedText(path, tried)) {}

}  // namespace sfgmp::io
