#pragma once
/// \file paths.hpp
/// \brief Where the datasets are: one rule for every face (CLI, Python, benchmarks, tests,
/// scripts/fetch_data.sh).

#include <stdexcept>
#include <string>
#include <vector>

namespace sfgmp::io {

/// \brief The dataset directory: `explicitDir` when it is not empty (a --data-dir option),
/// else $SFGMP_DATA when set and not empty, else `../shared/datasets` beside the source tree
/// this library was built from (when that folder exists), else `../shared/datasets` relative
/// to the working directory. The folder is not required to exist.
std::string dataDir(const std::string& explicitDir = "");

/// \brief The places an input path a user gives is looked for, in order: the path as given
/// (relative to the working directory); when it is relative, the same path inside the dataset
/// directory (dataDir(explicitDir)); and inside the source tree this library was built from,
/// when that exists, so the project's own small files (`datasets/intel_pairs.csv`) are found
/// from any working directory. Duplicates are left out.
std::vector<std::string> inputCandidates(const std::string& path,
                                         const std::string& explicitDir = "");

/// \brief The rule for every input path of every face (CLI, Python): the first of
/// inputCandidates() that exists. Throws InputNotFound naming the path and every place tried.
std::string resolveInput(const std::string& path, const std::string& explicitDir = "");

/// \brief An input path that is in none of the places tried (a std::runtime_error: an I/O
/// failure, exit code 1 in the CLI, FileNotFoundError in Python).
struct InputNotFound : std::runtime_error {
  InputNotFound(const std::string& path, const std::vector<std::string>& tried);
};

}  // namespace sfgmp::io
