#pragma once
/// \file import_detail.hpp
/// \brief What the OctoMap importer's sources share (private): errors naming the file, the
/// validated tree reader.

#include "sfgmp/types.hpp"

#include <octomap/ColorOcTree.h>
#include <octomap/OcTree.h>

#include <memory>
#include <string>

namespace sfgmp::octomap::detail {

/// \brief Throws std::runtime_error "PATH: WHAT".
[[noreturn]] void fail(const std::string& path, const std::string& what);

/// \brief An occupancy tree read and validated from a file; exactly one tree member is set.
struct LoadedTree {
  std::unique_ptr<::octomap::OcTree> ocTree;
  std::unique_ptr<::octomap::ColorOcTree> colorTree;
  std::string id;  ///< "OcTree" or "ColorOcTree"
};

/// \brief Reads the tree at `path` (.bt or .ot) after checking the whole node stream (bounds,
/// depth, node count against the header) and the memory budget, so that liboctomap never sees a
/// truncated or corrupt file; throws std::runtime_error naming the path and the problem.
LoadedTree loadTree(const std::string& path);

}  // namespace sfgmp::octomap::detail
