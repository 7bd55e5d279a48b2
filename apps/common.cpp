/// \file common.cpp
/// \brief What the subcommands share: registration, the dataset directory, progress, JSON.

#include "command.hpp"

#include "sfgmp/io/paths.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <stdexcept>

namespace sfgmp::cli {
namespace fs = std::filesystem;

std::vector<Command>& commands() {
  static std::vector<Command> all;
  return all;
}

Register::Register(std::string name, std::function<void(CLI::App&)> setup) {
  commands().push_back({std::move(name), std::move(setup)});
}

void addCommonOptions(CLI::App& app, CommonOptions& options) {
  app.add_option("--data-dir", options.dataDir,
                 "Dataset directory (default: $SFGMP_DATA, else ../shared/datasets)");
  app.add_flag("-q,--quiet", options.quiet, "No progress output on stderr");
}

std::string dataDir(const CommonOptions& options) { return io::dataDir(options.dataDir); }

std::string resolveInput(const std::string& path, const CommonOptions& options) {
  if (fs::exists(path)) return path;
  const fs::path inData = fs::path(dataDir(options)) / path;
  if (fs::path(path).is_relative() && fs::exists(inData)) return inData.string();
  throw std::runtime_error("input '" + path + "' not found (also looked for " + inData.string() +
                           ")");
}

Progress::Progress(std::string task, bool enabled)
    : task_(std::move(task)), enabled_(enabled), tty_(isatty(STDERR_FILENO) != 0) {}

Progress::~Progress() { finish(); }

void Progress::update(double fraction, const char* message) {
  if (!enabled_ || finished_) return;
  fraction = std::clamp(fraction, 0.0, 1.0);
  if (tty_) {
    const int width = 30;
    const int filled = static_cast<int>(std::lround(fraction * width));
    if (filled == lastWidth_ && message == nullptr) return;
    lastWidth_ = filled;
    std::fprintf(stderr, "\r%s [%s%s] %3d%% %s\x1b[K", task_.c_str(),
                 std::string(filled, '#').c_str(), std::string(width - filled, '.').c_str(),
                 static_cast<int>(fraction * 100), message ? message : "");
  } else {
    const int decile = static_cast<int>(fraction * 10);
    if (decile == lastDecile_) return;
    lastDecile_ = decile;
    std::fprintf(stderr, "%s: %3d%% %s\n", task_.c_str(), decile * 10, message ? message : "");
  }
  std::fflush(stderr);
}

void Progress::finish() {
  if (!enabled_ || finished_) return;
  finished_ = true;
  if (tty_ && lastWidth_ >= 0) std::fprintf(stderr, "\n");
}

void printJson(const nlohmann::json& j) { std::cout << j.dump() << std::endl; }

std::vector<double> parsePoint(const std::string& text, const std::string& what) {
  std::vector<double> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    char* end = nullptr;
    const double v = std::strtod(item.c_str(), &end);
    if (item.empty() || end == item.c_str() || *end != '\0' || !std::isfinite(v))
      throw CLI::ValidationError(what, "'" + text + "' is not a point x,y[,z] of finite numbers");
    out.push_back(v);
  }
  if (out.size() != 2 && out.size() != 3)
    throw CLI::ValidationError(what, "'" + text + "' must have 2 or 3 coordinates");
  return out;
}

}  // namespace sfgmp::cli
