/// \file main.cpp
/// \brief Entry point of the `sfgmp` tool: collects the registered subcommands and runs one.

#include "command.hpp"

#include "sfgmp/io/atomic_file.hpp"
#include "sfgmp/memory_budget.hpp"

#include <signal.h>
#include <unistd.h>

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

// SIGINT / SIGTERM: remove the temporary files of the outputs being written (the command's
// outputs are renamed into place together at its end, see main), say so, and exit 128 + signal.
extern "C" void onTerminatingSignal(int signal) {
  sfgmp::io::removeTemporaryFiles();
  static const char message[] = "\nsfgmp: interrupted; no output was written or changed\n";
  (void)!::write(STDERR_FILENO, message, sizeof message - 1);
  ::_exit(128 + signal);
}

void installSignalHandlers() {
  for (const int signal : {SIGINT, SIGTERM}) {
    struct sigaction previous{};
    ::sigaction(signal, nullptr, &previous);
    if (previous.sa_handler == SIG_IGN) continue;  // e.g. a background job: stay immune
    struct sigaction action{};
    action.sa_handler = onTerminatingSignal;
    sigemptyset(&action.sa_mask);
    ::sigaction(signal, &action, nullptr);
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "sfgmp — stochastic functional gradient motion planning on continuous occupancy "
      "(Hilbert) maps.\n"
      "Exit codes: 0 success, 1 failure (bad or unreadable input, I/O), 2 bad command line,\n"
      "3 plan computed but not collision-free, 130 / 143 interrupted by SIGINT / SIGTERM\n"
      "(a failed or interrupted command leaves every output file as it was)."};
  app.set_version_flag("--version", SFGMP_VERSION);
  app.require_subcommand(1);
  // Global options may also follow the subcommand (`sfgmp fit ... --max-memory 2G`).
  app.fallthrough();
  app.add_option_function<std::string>(
         "--max-memory",
         [](const std::string& text) {
           try {
             sfgmp::setMemoryBudget(sfgmp::parseByteSize(text, "--max-memory"));
           } catch (const sfgmp::InvalidArgument& e) {
             throw CLI::ValidationError(e.what());
           }
         },
         "Memory budget: every size read from a file or an option is checked against it before "
         "allocating (e.g. 6G, 512M, 1.5GiB, 50%; default $SFGMP_MAX_MEMORY, else half the RAM)")
      ->type_name("SIZE");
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
    sfgmp::memoryBudget();  // a malformed SFGMP_MAX_MEMORY is a usage error, reported first
  } catch (const sfgmp::InvalidArgument& e) {
    std::cerr << "sfgmp: " << e.what() << "\n";
    return sfgmp::cli::kUsage;
  }
  installSignalHandlers();
  // Every file the command writes is renamed into place together when it ends; a failure or a
  // signal before then leaves every output as it was.
  sfgmp::io::OutputGroup outputs;
  try {
    app.parse(argc, argv);
    outputs.commit();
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
    try {
      outputs.commit();  // the command finished and chose its exit code: its outputs stand
    } catch (const std::exception& failed) {
      std::cerr << "sfgmp: error: " << failed.what() << "\n";
      return sfgmp::cli::kError;
    }
    return e.code;
  } catch (const std::exception& e) {
    std::cerr << "sfgmp: error: " << e.what() << "\n";
    return sfgmp::cli::kError;
  }
  return sfgmp::cli::kOk;
}
