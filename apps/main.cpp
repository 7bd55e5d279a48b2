/// \file main.cpp
/// \brief Entry point of the `sfgmp` tool: collects the registered subcommands and runs one.

#include "command.hpp"

#include <cstdio>
#include <exception>
#include <iostream>
#include <string>

#ifndef SFGMP_VERSION
#define SFGMP_VERSION "unknown"
#endif

namespace {

// The first word of the command line that is neither an option of the main app nor an
// option's value, when it is not a command's name; empty otherwise. CLI11 alone would answer
// "A subcommand is required" for `sfgmp bogus`, and print the main help for `sfgmp bogus --help`.
std::string unknownCommand(CLI::App& app, int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    const std::string word = argv[i];
    if (word == "--") return {};
    if (word.size() > 1 && word[0] == '-') {
      const auto eq = word.find('=');
      const CLI::Option* option = app.get_option_no_throw(word.substr(0, eq));
      if (option != nullptr && eq == std::string::npos && option->get_items_expected_min() > 0)
        ++i;  // the option's value
      continue;
    }
    for (const CLI::App* command : app.get_subcommands({}))
      if (command->check_name(word)) return {};
    return word;
  }
  return {};
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "sfgmp — stochastic functional gradient motion planning on continuous occupancy "
      "(Hilbert) maps.\n"
      "Exit codes: 0 success, 1 failure (bad or unreadable input, I/O), 2 bad command line,\n"
      "3 plan computed but not collision-free."};
  app.set_version_flag("--version", SFGMP_VERSION);
  app.require_subcommand(1);
  for (auto& command : sfgmp::cli::commands()) command.setup(app);
  if (const std::string word = unknownCommand(app, argc, argv); !word.empty()) {
    std::string names;
    for (const auto& command : sfgmp::cli::commands())
      names += (names.empty() ? "" : ", ") + command.name;
    std::cerr << "sfgmp: unknown command '" << word << "' (commands: " << names
              << "; see sfgmp --help)\n";
    return sfgmp::cli::kUsage;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    // Validation errors raised inside a callback are usage errors too.
    std::cerr << "sfgmp: " << e.what() << "\n";
    if (e.get_exit_code() == 0) return sfgmp::cli::kOk;
    return sfgmp::cli::kUsage;
  } catch (const sfgmp::cli::Exit& e) {
    return e.code;
  } catch (const std::exception& e) {
    std::cerr << "sfgmp: error: " << e.what() << "\n";
    return sfgmp::cli::kError;
  }
  return sfgmp::cli::kOk;
}
