/// \file common.cpp
/// \brief What the subcommands share: registration, the dataset directory, progress, JSON.

#include "command.hpp"

#include "sfgmp/io/paths.hpp"
#include "sfgmp/names.hpp"

#include <unistd.h>

#include <algorithm>
#include <cctype>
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
  return io::resolveInput(path, options.dataDir);
}

namespace {

// The option a word names in `app` ("--gamma", "--gamma=3", "-q"), or nullptr.
const CLI::Option* optionOf(const CLI::App& app, const std::string& word) {
  return app.get_option_no_throw(word.substr(0, word.find('=')));
}

bool isOptionWord(const std::string& word) {
  if (word.size() < 2 || word[0] != '-') return false;
  // "-1", "-6.72,0.06": a negative number is a value, not an option.
  return !(std::isdigit(static_cast<unsigned char>(word[1])) || word[1] == '.');
}

// Every flag of `app` as the user types it ("--start", "-o").
std::vector<std::string> flagsOf(const CLI::App& app) {
  std::vector<std::string> out;
  for (const CLI::Option* option : app.get_options()) {
    for (const std::string& name : option->get_lnames()) out.push_back("--" + name);
    for (const std::string& name : option->get_snames()) out.push_back("-" + name);
  }
  return out;
}

std::vector<const CLI::App*> commandsOf(const CLI::App& app) {
  return app.get_subcommands(std::function<bool(const CLI::App*)>{});
}

const CLI::App* findCommand(const CLI::App& app, const std::string& name) {
  for (const CLI::App* command : commandsOf(app))
    if (command->check_name(name)) return command;
  return nullptr;
}

std::vector<std::string> commandNames(const CLI::App& app) {
  std::vector<std::string> out;
  for (const CLI::App* command : commandsOf(app)) out.push_back(command->get_name());
  return out;
}

std::string commandList(const CLI::App& app) {
  std::string s;
  for (const std::string& name : commandNames(app)) s += (s.empty() ? "" : ", ") + name;
  return s;
}

[[noreturn]] void unknownCommand(const CLI::App& app, const std::string& word) {
  throw UsageError("unknown command '" + word + "'" + didYouMean(word, commandNames(app)) +
                   "; the commands are " + commandList(app) + " (sfgmp help CMD)");
}

}  // namespace

std::vector<std::string> checkCommandLine(const CLI::App& app, int argc, char** argv) {
  std::vector<std::string> args(argv, argv + argc);
  // The command: the first word that is neither an option of the main app nor its value.
  std::size_t at = 1;
  for (; at < args.size(); ++at) {
    const std::string& word = args[at];
    if (word == "--") return args;
    if (!isOptionWord(word)) break;
    // An option the main app does not know may be a command's (`sfgmp -q bogus`): the command
    // word decides; CLI11 names it when the command is known.
    const CLI::Option* option = optionOf(app, word);
    if (option != nullptr && word.find('=') == std::string::npos &&
        option->get_items_expected_min() > 0)
      ++at;
  }
  if (at >= args.size()) {
    for (const std::string& word : args)
      if (word == "-h" || word == "--help" || word == "--version") return args;
    throw UsageError("a command is required: " + commandList(app) + " (sfgmp help CMD)");
  }
  if (args[at] == "help") {  // sfgmp help [CMD] = sfgmp [CMD] --help
    std::vector<std::string> out(args.begin(), args.begin() + static_cast<long>(at));
    if (at + 1 < args.size()) {
      if (findCommand(app, args[at + 1]) == nullptr) unknownCommand(app, args[at + 1]);
      out.push_back(args[at + 1]);
    }
    out.push_back("--help");
    return out;
  }
  const CLI::App* command = findCommand(app, args[at]);
  if (command == nullptr) unknownCommand(app, args[at]);
  // The command's options (the main app's fall through to it).
  for (std::size_t i = at + 1; i < args.size(); ++i) {
    const std::string& word = args[i];
    if (word == "--") break;
    if (!isOptionWord(word)) continue;
    const CLI::Option* option = optionOf(*command, word);
    if (option == nullptr) option = optionOf(app, word);
    if (option == nullptr) {
      const std::string name = word.substr(0, word.find('='));
      std::vector<std::string> flags = flagsOf(*command);
      for (const std::string& f : flagsOf(app)) flags.push_back(f);
      throw UsageError("unknown option '" + name + "' for 'sfgmp " + command->get_name() + "'" +
                       didYouMean(name, flags) + " (sfgmp help " + command->get_name() + ")");
    }
    if (word.find('=') == std::string::npos && option->get_items_expected_min() > 0) ++i;
  }
  return args;
}

Progress::Progress(std::string task, bool enabled)
    : task_(std::move(task)), enabled_(enabled), tty_(isatty(STDERR_FILENO) != 0) {}

Progress::~Progress() { finish(); }

namespace {

// "about 3 min 20 s left", "about 40 s left"; "" before there is a rate to extrapolate.
std::string timeLeft(double fraction, double elapsed) {
  if (fraction < 0.02 || fraction >= 1.0 || elapsed < 1.0) return {};
  const long left = std::lround(elapsed * (1.0 - fraction) / fraction);
  std::string s = "about ";
  if (left >= 3600) s += std::to_string(left / 3600) + " h " + std::to_string(left % 3600 / 60) + " min";
  else if (left >= 60) s += std::to_string(left / 60) + " min " + std::to_string(left % 60) + " s";
  else s += std::to_string(left) + " s";
  return s + " left";
}

}  // namespace

void Progress::update(double fraction, const char* message) {
  if (!enabled_ || finished_) return;
  fraction = std::clamp(fraction, 0.0, 1.0);
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  std::string text = message ? message : "";
  if (const std::string eta = timeLeft(fraction, elapsed); !eta.empty())
    text += (text.empty() ? "(" : " (") + eta + ")";
  message = text.c_str();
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

namespace {
bool printed = false;
}  // namespace

void printJson(nlohmann::json j) {
  if (!j.contains("success")) j["success"] = true;
  if (!j.contains("status")) j["status"] = "ok";
  std::cout << j.dump() << std::endl;
  printed = true;
}

bool jsonPrinted() { return printed; }

void printFailureJson(int argc, char** argv, const std::string& status, const std::string& error) {
  if (printed) return;
  bool json = false;
  for (int i = 1; i < argc && std::string(argv[i]) != "--"; ++i)
    json = json || std::string(argv[i]) == "--json";
  if (json) printJson({{"success", false}, {"status", status}, {"error", error}});
}

namespace {
std::string orList(const std::vector<std::string>& items) {
  std::string list;
  for (std::size_t i = 0; i < items.size(); ++i)
    list += (i == 0 ? "" : i + 1 == items.size() ? " or " : ", ") + items[i];
  return list;
}
}  // namespace

CLI::Validator oneOf(const std::vector<std::string>& names) {
  const std::string list = orList(names);
  return CLI::Validator(
      [names, list](std::string& value) -> std::string {
        if (std::find(names.begin(), names.end(), value) != names.end()) return {};
        return "'" + value + "' is not one of " + list + didYouMean(value, names);
      },
      "{" + list + "}");
}

CLI::Validator outputFormat(const std::vector<std::string>& extensions) {
  const std::string list = orList(extensions);
  return CLI::Validator(
      [extensions, list](std::string& path) -> std::string {
        std::string e = fs::path(path).extension().string();
        for (auto& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
        if (std::find(extensions.begin(), extensions.end(), e) != extensions.end()) return {};
        return "'" + path + "' is not a known output format: the name must end in " + list +
               didYouMean(e, extensions);
      },
      list);
}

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
