#pragma once
/// \file command.hpp
/// \brief Self-registering subcommands of the `sfgmp` tool and what they share.

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <chrono>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace sfgmp::cli {

/// \brief Exit codes of every subcommand (documented in `sfgmp --help` and the README).
enum ExitCode : int {
  kOk = 0,          ///< success
  kError = 1,       ///< the work failed (unreadable or malformed input, I/O error, ...)
  kUsage = 2,       ///< bad command line: unknown option, invalid value
  kPlanFailed = 3,  ///< `plan`: a path was computed but is not collision-free (JSON still printed)
};

/// \brief A bad command line found before CLI11 parses it (exit code 2).
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// \brief Reads the command line before CLI11 does, for what CLI11 alone gets wrong: `sfgmp
/// help [CMD]` becomes `sfgmp [CMD] --help`; an unknown command, and an unknown option of the
/// command, is named with the closest valid one (CLI11 would answer "A subcommand is required",
/// print the main help, or name a required option that is missing instead). Returns the
/// arguments to parse (argv[0] included); throws UsageError.
std::vector<std::string> checkCommandLine(const CLI::App& app, int argc, char** argv);

/// \brief Thrown by a subcommand to end with a specific exit code after printing its output.
struct Exit {
  int code;
};

/// \brief A subcommand: `setup` adds it to the app and installs its callback.
struct Command {
  std::string name;
  std::function<void(CLI::App&)> setup;
};

/// \brief All registered subcommands, in registration order.
std::vector<Command>& commands();

/// \brief Registers a subcommand at static-initialisation time: `static Register r{"fit", f};`
struct Register {
  Register(std::string name, std::function<void(CLI::App&)> setup);
};

/// \brief Options every subcommand understands.
struct CommonOptions {
  std::string dataDir;  ///< --data-dir (else $SFGMP_DATA, else ../shared/datasets)
  bool json = false;    ///< --json: one JSON object on stdout
  bool quiet = false;   ///< --quiet: no progress on stderr
};

/// \brief Adds --data-dir and --quiet to `app` (--json is per command).
void addCommonOptions(CLI::App& app, CommonOptions& options);

/// \brief The dataset directory: --data-dir, else $SFGMP_DATA, else ../shared/datasets beside
/// the project root (or the working directory).
std::string dataDir(const CommonOptions& options);

/// \brief An input path by the one rule (io::resolveInput): as given when it exists, else in
/// the dataset directory, else in the source tree; throws io::InputNotFound naming every place.
std::string resolveInput(const std::string& path, const CommonOptions& options);

/// \brief Progress on stderr: a bar on a terminal, plain lines (every 10 %) otherwise; once
/// 2 % is done and a second has passed, each report carries an estimate of the time left
/// (elapsed x (1 - f) / f: the work so far, extrapolated at its own rate).
class Progress {
 public:
  Progress(std::string task, bool enabled);
  ~Progress();
  /// \brief Reports fraction in [0, 1] with an optional message.
  void update(double fraction, const char* message = nullptr);
  /// \brief Ends the line (called by the destructor too).
  void finish();

 private:
  std::string task_;
  bool enabled_;
  bool tty_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  int lastDecile_ = -1;
  int lastWidth_ = -1;
  bool finished_ = false;
};

/// \brief Prints `j` as one line on stdout: a command's one JSON object. Adds "success": true
/// and "status": "ok" when `j` has no such field.
void printJson(nlohmann::json j);

/// \brief True once printJson has printed the command's object.
bool jsonPrinted();

/// \brief When `--json` is on the command line and no object was printed yet, prints the
/// outcome of a failed command: {"success": false, "status": status, "error": error}.
/// `status` is "usage_error" (exit 2) or "error" (exit 1).
void printFailureJson(int argc, char** argv, const std::string& status, const std::string& error);

/// \brief Accepts one of `names` (exactly); anything else is a command-line error naming the
/// choices and the closest one ("'corse' is not one of coarse or straight (did you mean
/// 'coarse'?)").
CLI::Validator oneOf(const std::vector<std::string>& names);

/// \brief Checks that an output file's name ends in one of `extensions` (any case, e.g.
/// {".hds", ".csv"}): an unknown extension is a command-line error (exit 2), never a silent
/// choice of format.
CLI::Validator outputFormat(const std::vector<std::string>& extensions);

/// \brief Parses "x,y" or "x,y,z"; throws CLI::ValidationError naming `what` and the value.
std::vector<double> parsePoint(const std::string& text, const std::string& what);

}  // namespace sfgmp::cli
