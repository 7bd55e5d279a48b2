#pragma once
/// \file import_detail.hpp
/// \brief What the OctoMap importer's sources share (private): errors naming the file, the
/// validated tree reader and the crop check of both option structs.

#include "sfgmp/types.hpp"

#include <octomap/ColorOcTree.h>
#include <octomap/OcTree.h>

#include <memory>
#include <optional>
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

/// \brief Throws InvalidArgument "OWNER.crop must be ..." unless `crop` is empty or a finite box
/// with lo <= hi.
void checkCrop(const std::optional<Box<3>>& crop, const char* owner);

}  // namespace sfgmp::octomap::detail
