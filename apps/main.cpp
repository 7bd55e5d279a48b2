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
#include <vector>

#ifndef SFGMP_VERSION
#define SFGMP_VERSION "unknown"
#endif

namespace {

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
  try {
    sfgmp::memoryBudget();  // a malformed SFGMP_MAX_MEMORY is a usage error, reported first
  } catch (const sfgmp::InvalidArgument& e) {
    std::cerr << "sfgmp: " << e.what() << "\n";
    return sfgmp::cli::kUsage;
  }
  // Mistakes CLI11 would misname (an unknown command or option, `sfgmp help CMD`) first.
  std::vector<std::string> args;
  try {
    args = sfgmp::cli::checkCommandLine(app, argc, argv);
  } catch (const sfgmp::cli::UsageError& e) {
    std::cerr << "sfgmp: " << e.what() << "\n";
    sfgmp::cli::printFailureJson(argc, argv, "usage_error", e.what());
    return sfgmp::cli::kUsage;
  }
  std::vector<char*> words;
  for (std::string& a : args) words.push_back(a.data());
  installSignalHandlers();
  // Every file the command writes is renamed into place together when it ends; a failure or a
  // signal before then leaves every output as it was.
  sfgmp::io::OutputGroup outputs;
  try {
    app.parse(static_cast<int>(words.size()), words.data());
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
    sfgmp::cli::printFailureJson(argc, argv, "usage_error", e.what());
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
    sfgmp::cli::printFailureJson(argc, argv, "error", e.what());
    return sfgmp::cli::kError;
  }
  return sfgmp::cli::kOk;
}
