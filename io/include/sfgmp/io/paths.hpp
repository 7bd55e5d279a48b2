#pragma once
/// \file paths.hpp
/// \brief Where the datasets are: one rule for every face (CLI, Python, benchmarks, tests,
/// scripts/fetch_data.sh).

#include <string>

namespace sfgmp::io {

/// \brief The dataset directory: `explicitDir` when it is not empty (a --data-dir option),
/// else $SFGMP_DATA when set and not empty, else `../shared/datasets` beside the source tree
/// this library was built from (when that folder exists), else `../shared/datasets` relative
/// to the working directory. The folder is not required to exist.
std::string dataDir(const std::string& explicitDir = "");

}  // namespace sfgmp::io
