/// \file tree_file.cpp
/// \brief OctoMap tree files (.bt, .ot) validated byte by byte before liboctomap reads them (see
/// import_detail.hpp).

#include "import_detail.hpp"

#include "sfgmp/io/atomic_file.hpp"
#include "sfgmp/io/binary.hpp"
#include "sfgmp/memory_budget.hpp"

#include <array>
#include <cmath>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string_view>

namespace sfgmp::octomap::detail {

void fail(const std::string& path, const std::string& what) {
  throw std::runtime_error(path + ": " + what);
}

namespace {

constexpr int kTreeDepth = 16;  // OctoMap's fixed maximum depth

// --- tree file validation -----------------------------------------------------------------

enum class TreeFormat { Binary, Full };

struct TreeHeader {
  TreeFormat format = TreeFormat::Binary;
  std::string id;
  std::uint64_t size = 0;
  double resolution = 0;
  std::size_t dataOffset = 0;
};

TreeHeader parseTreeHeader(const std::string& bytes, const std::string& path) {
  static const std::string binaryHeader = "# Octomap OcTree binary file";
  static const std::string fullHeader = "# Octomap OcTree file";
  TreeHeader h;
  std::size_t pos = bytes.find('\n');
  if (pos == std::string::npos) fail(path, "not an OctoMap file (no header line)");
  const std::string_view first(bytes.data(), pos);
  if (first.compare(0, binaryHeader.size(), binaryHeader) == 0)
    h.format = TreeFormat::Binary;
  else if (first.compare(0, fullHeader.size(), fullHeader) == 0)
    h.format = TreeFormat::Full;
  else
    fail(path, "not an OctoMap tree: the first line must start with '" + binaryHeader +
                   "' (.bt) or '" + fullHeader +
                   "' (.ot); old headerless .bt files must be converted with "
                   "OctoMap's convert_octree");
  ++pos;
  bool haveSize = false;
  while (true) {
    if (pos >= bytes.size()) fail(path, "truncated OctoMap header (no 'data' line)");
    const std::size_t end = bytes.find('\n', pos);
    if (end == std::string::npos) fail(path, "truncated OctoMap header (no 'data' line)");
    std::istringstream line(bytes.substr(pos, end - pos));
    pos = end + 1;
    std::string key;
    if (!(line >> key) || key[0] == '#') continue;
    if (key == "data") break;
    if (key == "id") {
      line >> h.id;
    } else if (key == "size") {
      long long n = -1;
      if (!(line >> n) || n < 0) fail(path, "invalid 'size' in the OctoMap header");
      h.size = static_cast<std::uint64_t>(n);
      haveSize = true;
    } else if (key == "res") {
      if (!(line >> h.resolution) || !std::isfinite(h.resolution) || !(h.resolution > 0))
        fail(path, "invalid 'res' in the OctoMap header");
    }
  }
  if (h.id == "1") h.id = "OcTree";  // deprecated id, as OctoMap itself accepts
  if (h.id.empty()) fail(path, "the OctoMap header has no 'id'");
  if (!(h.resolution > 0)) fail(path, "the OctoMap header has no 'res'");
  if (!haveSize) fail(path, "the OctoMap header has no 'size'");
  h.dataOffset = pos;
  return h;
}

// Walks the node stream exactly as OctoMap will read it, with bounds and depth checks.
class TreeWalker {
 public:
  TreeWalker(const std::string& bytes, std::size_t offset, const std::string& path,
             std::size_t dataBytes)
      : reader_(bytes, path), path_(path), dataBytes_(dataBytes) {
    reader_.skip(offset, "OctoMap header");
  }

  std::uint64_t binary() {
    nodes_ = 1;
    binaryNode(0);
    return nodes_;
  }
  std::uint64_t full() {
    nodes_ = 1;
    fullNode(0);
    return nodes_;
  }

 private:
  void binaryNode(int depth) {
    const unsigned bits = reader_.unsignedLE<2>("OctoMap tree node");
    std::array<bool, 8> inner{};
    for (int i = 0; i < 8; ++i) {
      const unsigned pair = (bits >> (2 * i)) & 3u;  // bit 2i: "free", bit 2i+1: "occupied"
      if (pair == 0) continue;
      ++nodes_;
      if (pair == 3) {
        if (depth + 1 >= kTreeDepth)
          fail(path_, "corrupt OctoMap tree: inner node below the maximum depth at byte " +
                          std::to_string(reader_.offset()));
        inner[static_cast<std::size_t>(i)] = true;
      }
    }
    for (int i = 0; i < 8; ++i)
      if (inner[static_cast<std::size_t>(i)]) binaryNode(depth + 1);
  }

  void fullNode(int depth) {
    reader_.need(dataBytes_, "OctoMap tree node data");
    const std::size_t at = reader_.offset();
    const float logOdds = reader_.f32("OctoMap node occupancy");
    if (!std::isfinite(logOdds))
      fail(path_, "corrupt OctoMap tree: non-finite occupancy at byte " + std::to_string(at));
    reader_.skip(dataBytes_ - 4, "OctoMap node data");
    const unsigned children = reader_.u8("OctoMap node children");
    if (children != 0 && depth + 1 > kTreeDepth)
      fail(path_, "corrupt OctoMap tree: node below the maximum depth at byte " +
                      std::to_string(reader_.offset()));
    for (int i = 0; i < 8; ++i)
      if (children & (1u << i)) {
        ++nodes_;
        fullNode(depth + 1);
      }
  }

  io::ByteReader reader_;
  const std::string& path_;
  std::size_t dataBytes_;
  std::uint64_t nodes_ = 0;
};

// Debian's liboctomap is built with its debug messages on ("Reading binary octree type ...");
// the reads below are validated first, so all it would print is that chatter: keep it off
// stderr while OctoMap reads.
class QuietCerr {
 public:
  QuietCerr() : saved_(std::cerr.rdbuf(nullptr)) {}
  ~QuietCerr() { std::cerr.rdbuf(saved_); }
  QuietCerr(const QuietCerr&) = delete;
  QuietCerr& operator=(const QuietCerr&) = delete;

 private:
  std::streambuf* saved_;
};

}  // namespace

LoadedTree loadTree(const std::string& path) {
  const std::string bytes = io::readFile(path);
  const TreeHeader h = parseTreeHeader(bytes, path);
  std::size_t nodeData = 0;
  if (h.format == TreeFormat::Binary) {
    if (h.id != "OcTree" && h.id != "ColorOcTree")
      fail(path, "unsupported tree type '" + h.id + "' in a .bt file");
  } else if (h.id == "OcTree") {
    nodeData = 4;  // float log-odds
  } else if (h.id == "ColorOcTree") {
    nodeData = 4 + 3;  // float log-odds, r g b
  } else {
    fail(path, "unsupported tree type '" + h.id + "' (supported: OcTree, ColorOcTree)");
  }
  if (h.size == 0) {  // an empty tree has no node data at all
    LoadedTree empty;
    empty.ocTree = std::make_unique<::octomap::OcTree>(h.resolution);
    empty.id = h.id;
    return empty;
  }
  std::uint64_t nodes = 0;
  {
    TreeWalker walker(bytes, h.dataOffset, path, nodeData);
    nodes = h.format == TreeFormat::Binary ? walker.binary() : walker.full();
  }
  if (nodes != h.size)
    fail(path, "corrupt OctoMap tree: the header says " + std::to_string(h.size) +
                   " nodes, the data holds " + std::to_string(nodes));
  // An OctoMap node with its share of its parent's child-pointer array and the allocator's
  // overhead; a ColorOcTree node adds its colour.
  checkMemory(static_cast<double>(nodes), 64,
              path + ": octree of " + std::to_string(nodes) + " nodes");

  std::istringstream in(bytes);
  const QuietCerr quiet;
  LoadedTree tree;
  tree.id = h.id;
  if (h.format == TreeFormat::Binary) {
    // A .bt stores occupied/free only; it is read into an OcTree whatever its id says.
    tree.ocTree = std::make_unique<::octomap::OcTree>(h.resolution);
    if (!tree.ocTree->readBinary(in)) fail(path, "OctoMap could not read the tree");
    tree.id = "OcTree";
  } else {
    std::unique_ptr<::octomap::AbstractOcTree> any(::octomap::AbstractOcTree::read(in));
    if (!any) fail(path, "OctoMap could not read the tree");
    if (auto* t = dynamic_cast<::octomap::ColorOcTree*>(any.get())) {
      any.release();
      tree.colorTree.reset(t);
    } else if (auto* t2 = dynamic_cast<::octomap::OcTree*>(any.get())) {
      any.release();
      tree.ocTree.reset(t2);
    } else {
      fail(path, "unsupported tree type '" + h.id + "'");
    }
  }
  return tree;
}

}  // namespace sfgmp::octomap::detail
