/// \file map_file.cpp
/// \brief The Hilbert map file (.hmap).
///
/// Version 2 layout (little-endian; f64 = IEEE-754 binary64, bit-exact):
///   header   magic "SFGMPMAP" | u32 version | u32 dimension D | u32 feature kind | u32 0
///   options  i32 features | f64 gamma, spacing, cutoff | i32 components | i32 centres |
///            f64 margin, l2, l1, learningRate, decaySteps, decayPower | i32 epochs | u64 seed
///            (HilbertMapOptions::threads is not stored: it does not change the map)
///   bounds   D x f64 lo | D x f64 hi
///   training i64 steps
///   features sparse:  D x f64 origin | f64 spacing, gamma, cutoff | u32 block edge E (8) |
///                     u64 B | B x D i32 block coordinates, in slot order
///            fourier: f64 gamma | u64 M | M x D f64 omega (row by row) | M x f64 phase
///            nystrom: f64 gamma | u64 M | M x D f64 centres (row by row); the normalisation
///                     K_mm^{-1/2} is recomputed from them (deterministic)
///   weights  u64 M | M x f64 w (sparse: M = B E^D, block by block as SparseFeatures orders them)
///   trailer  u64 FNV-1a 64 of every byte before it
/// Version 1 differs only in the sparse features, a dense grid: D x f64 origin | D x i32 node
/// counts | f64 spacing, gamma, cutoff, with one weight per node (node i_0 + n_0 (i_1 + n_1 i_2)).
/// It loads into blocks holding the grid's non-zero weights (the same field: the other weights
/// are zero). Every count is checked against the bytes left, and the memory the map will take
/// against the memory budget, before anything is allocated; the checksum is checked before the
/// body is parsed, and the body must end exactly at the trailer.

#include "sfgmp/io/map_file.hpp"

#include "sfgmp/io/binary.hpp"
#include "sfgmp/io/atomic_file.hpp"
#include "sfgmp/memory_budget.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string_view>

namespace sfgmp::io {
namespace {

constexpr char kMagic[8] = {'S', 'F', 'G', 'M', 'P', 'M', 'A', 'P'};
constexpr std::uint32_t kVersion = 2;
constexpr std::size_t kHeaderBytes = 24;
constexpr std::size_t kChecksumBytes = 8;
constexpr std::uint64_t kMaxSparse = 100'000'000;  // weights of a version-1 dense grid
constexpr std::uint64_t kMaxDense = 1u << 24;      // Fourier components
constexpr std::uint64_t kMaxNystrom = 1u << 15;    // Nystrom centres (K_mm is M x M)

void writeOptions(ByteWriter& w, const HilbertMapOptions& o) {
  w.i32(static_cast<std::int32_t>(o.features));
  w.f64(o.gamma);
  w.f64(o.spacing);
  w.f64(o.cutoff);
  w.i32(o.components);
  w.i32(static_cast<std::int32_t>(o.centres));
  w.f64(o.margin);
  w.f64(o.l2);
  w.f64(o.l1);
  w.f64(o.learningRate);
  w.f64(o.decaySteps);
  w.f64(o.decayPower);
  w.i32(o.epochs);
  w.u64(o.seed);
}

HilbertMapOptions readOptions(ByteReader& r) {
  HilbertMapOptions o;
  const std::int32_t kind = r.i32("options.features");
  if (kind < 0 || kind > 2)
    r.fail("unknown feature kind " + std::to_string(kind) + " in the options");
  o.features = static_cast<FeatureKind>(kind);
  o.gamma = r.finite("options.gamma");
  o.spacing = r.finite("options.spacing");
  o.cutoff = r.finite("options.cutoff");
  o.components = r.i32("options.components");
  const std::int32_t centres = r.i32("options.centres");
  if (centres < static_cast<int>(NystromCentres::KMeans) ||
      centres > static_cast<int>(NystromCentres::Supervised))
    r.fail("unknown Nystrom centre method " + std::to_string(centres));
  o.centres = static_cast<NystromCentres>(centres);
  o.margin = r.finite("options.margin");
  o.l2 = r.finite("options.l2");
  o.l1 = r.finite("options.l1");
  o.learningRate = r.finite("options.learningRate");
  o.decaySteps = r.finite("options.decaySteps");
  o.decayPower = r.finite("options.decayPower");
  o.epochs = r.i32("options.epochs");
  o.seed = r.u64("options.seed");
  return o;
}

template <int D>
void writePoints(ByteWriter& w, const PointSet<D>& p) {
  for (Eigen::Index i = 0; i < p.rows(); ++i)
    for (int d = 0; d < D; ++d) w.f64(p(i, d));
}

template <int D>
PointSet<D> readPoints(ByteReader& r, std::uint64_t rows, const char* what) {
  r.need(rows * D * 8, what);  // rows was checked against the bytes left by ByteReader::count
  PointSet<D> p(static_cast<Eigen::Index>(rows), D);
  for (Eigen::Index i = 0; i < p.rows(); ++i)
    for (int d = 0; d < D; ++d) p(i, d) = r.finite(what);
  return p;
}

}  // namespace

template <int D>
std::string encodeMap(const HilbertMap<D>& map) {
  const FeatureMap<D>& features = map.features();
  ByteWriter w;
  w.reserve(512 + static_cast<std::size_t>(features.size()) * 8 +
            (features.kind() == FeatureKind::Sparse ? 0 : static_cast<std::size_t>(features.size()) * 8 * (D + 1)));
  w.raw(kMagic, sizeof kMagic);
  w.u32(kVersion);
  w.u32(static_cast<std::uint32_t>(D));
  w.u32(static_cast<std::uint32_t>(features.kind()));
  w.u32(0);
  writeOptions(w, map.options());
  const Box<D> bounds = map.bounds();
  for (int d = 0; d < D; ++d) w.f64(bounds.lo[d]);
  for (int d = 0; d < D; ++d) w.f64(bounds.hi[d]);
  w.i64(map.steps());
  switch (features.kind()) {
    case FeatureKind::Sparse: {
      const auto& f = dynamic_cast<const SparseFeatures<D>&>(features);
      for (int d = 0; d < D; ++d) w.f64(f.origin()[d]);
      w.f64(f.spacing());
      w.f64(f.gamma());
      w.f64(f.cutoff());
      w.u32(SparseFeatures<D>::kBlockEdge);
      w.u64(f.blocks().size());
      for (const auto& b : f.blocks())
        for (int d = 0; d < D; ++d) w.i32(b[d]);
      break;
    }
    case FeatureKind::Fourier: {
      const auto& f = dynamic_cast<const RandomFourierFeatures<D>&>(features);
      w.f64(f.gamma());
      w.u64(static_cast<std::uint64_t>(f.size()));
      writePoints<D>(w, f.omega());
      for (Eigen::Index i = 0; i < f.phase().size(); ++i) w.f64(f.phase()[i]);
      break;
    }
    case FeatureKind::Nystrom: {
      const auto& f = dynamic_cast<const NystromFeatures<D>&>(features);
      w.f64(f.gamma());
      w.u64(static_cast<std::uint64_t>(f.size()));
      writePoints<D>(w, f.centres());
      break;
    }
  }
  const Eigen::VectorXd& weights = map.weights();
  w.u64(static_cast<std::uint64_t>(weights.size()));
  for (Eigen::Index i = 0; i < weights.size(); ++i) w.f64(weights[i]);
  const std::uint64_t sum = fnv1a64(w.bytes().data(), w.bytes().size());
  w.u64(sum);
  return std::move(w.bytes());
}

namespace {

// Version 2 sparse features: the lattice and its blocks.
template <int D>
std::unique_ptr<SparseFeatures<D>> readBlocks(ByteReader& r, double bytesPerFeature) {
  Vec<D> origin;
  for (int d = 0; d < D; ++d) origin[d] = r.finite("sparse lattice origin");
  const double spacing = r.finite("sparse spacing");
  const double gamma = r.finite("sparse gamma");
  const double cutoff = r.finite("sparse cutoff");
  const std::uint32_t edge = r.u32("sparse block edge");
  if (edge != SparseFeatures<D>::kBlockEdge)
    r.fail("sparse blocks of edge " + std::to_string(edge) + " (this build stores " +
           std::to_string(SparseFeatures<D>::kBlockEdge) + ")");
  // Each block is followed (later) by its kBlockSize weights: count both against the file.
  const std::uint64_t nBlocks = r.count("sparse block count",
                                        D * 4 + SparseFeatures<D>::kBlockSize * 8, UINT32_MAX);
  checkMemory(static_cast<double>(nBlocks) * SparseFeatures<D>::kBlockSize, bytesPerFeature,
              r.name() + ": sparse feature blocks");
  std::vector<typename SparseFeatures<D>::Block> blocks(static_cast<std::size_t>(nBlocks));
  for (auto& b : blocks)
    for (int d = 0; d < D; ++d) b[d] = r.i32("sparse block coordinate");
  auto f = std::make_unique<SparseFeatures<D>>(origin, spacing, gamma, cutoff);
  f->addBlocks(blocks, bytesPerFeature, r.name() + ": sparse feature blocks");
  return f;
}

// Version 1 sparse features, a dense grid of counts[0] x ... nodes: reads its weights too (they
// follow the features) and returns them in `weights`, re-indexed into the blocks that hold the
// grid's non-zero weights.
template <int D>
std::unique_ptr<SparseFeatures<D>> readDenseGrid(ByteReader& r, Eigen::VectorXd& weights) {
  Vec<D> origin;
  Eigen::Matrix<int, D, 1> counts;
  for (int d = 0; d < D; ++d) origin[d] = r.finite("sparse grid origin");
  std::uint64_t total = 1;
  for (int d = 0; d < D; ++d) {
    counts[d] = r.i32("sparse grid node count");
    if (counts[d] <= 0)
      r.fail("sparse grid node count " + std::to_string(counts[d]) + " is not positive");
    total *= static_cast<std::uint64_t>(counts[d]);
    if (total > kMaxSparse)
      r.fail("sparse grid of more than " + std::to_string(kMaxSparse) + " nodes (corrupt file?)");
  }
  const double spacing = r.finite("sparse spacing");
  const double gamma = r.finite("sparse gamma");
  const double cutoff = r.finite("sparse cutoff");
  if (total > r.remaining() / 8)
    r.fail("sparse grid of " + std::to_string(total) +
           " nodes needs more weights than the file holds");
  const std::uint64_t m = r.count("weight count", 8, kMaxSparse);
  if (m != total) r.fail(std::to_string(m) + " weights for " + std::to_string(total) + " features");
  checkMemory(static_cast<double>(total), 8 + HilbertMap<D>::kBytesPerFeature,
              r.name() + ": sparse grid of " + std::to_string(total) + " nodes");
  std::vector<double> grid(static_cast<std::size_t>(total));
  for (double& w : grid) w = r.finite("weight");
  using Block = typename SparseFeatures<D>::Block;
  constexpr int kEdge = SparseFeatures<D>::kBlockEdge;
  auto nodeOf = [&](std::uint64_t j) {
    Eigen::Matrix<int, D, 1> n;
    for (int d = 0; d < D; ++d) {
      n[d] = static_cast<int>(j % static_cast<std::uint64_t>(counts[d]));
      j /= static_cast<std::uint64_t>(counts[d]);
    }
    return n;
  };
  BlockIndex<D> seen;
  std::vector<std::uint64_t> keys;
  for (std::uint64_t j = 0; j < total; ++j) {
    if (grid[static_cast<std::size_t>(j)] == 0.0) continue;
    const Block b = nodeOf(j) / kEdge;  // nodes are >= 0
    const std::uint64_t key = BlockIndex<D>::pack(b);
    if (seen.insert(key, 0)) keys.push_back(key);
  }
  std::sort(keys.begin(), keys.end(), [](std::uint64_t a, std::uint64_t b) {
    return BlockIndex<D>::morton(a) < BlockIndex<D>::morton(b);
  });
  std::vector<Block> blocks;
  for (std::uint64_t k : keys) blocks.push_back(BlockIndex<D>::unpack(k));
  auto f = std::make_unique<SparseFeatures<D>>(origin, spacing, gamma, cutoff);
  f->addBlocks(blocks, HilbertMap<D>::kBytesPerFeature, r.name() + ": sparse feature blocks");
  weights = Eigen::VectorXd::Zero(f->size());
  for (std::uint64_t j = 0; j < total; ++j) {
    const double w = grid[static_cast<std::size_t>(j)];
    if (w == 0.0) continue;
    const Eigen::Matrix<int, D, 1> n = nodeOf(j);
    const Block b = n / kEdge;
    int local = 0;
    for (int d = D - 1; d >= 0; --d) local = local * kEdge + (n[d] - kEdge * b[d]);
    weights[f->slot(b) * SparseFeatures<D>::kBlockSize + local] = w;
  }
  return f;
}

// A Fourier map's occupancy sums w_j sqrt(2 / M) cos(omega_j . x + b_j), its gradient
// w_j sqrt(2 / M) sin(omega_j . x + b_j) omega_j: finite frequencies, phases and weights can still
// overflow there (cos(inf) is NaN), so the file must bound them: every argument finite over the
// map's bounds, sum |w_j| and sum |w_j| |omega_j|_1 finite (then no query inside the bounds is
// NaN or infinite; sqrt(2 / M) <= 2 is the margin). A map trained from data is far from these.
template <int D>
void checkFourierRange(ByteReader& r, const RandomFourierFeatures<D>& f,
                       const Eigen::VectorXd& w, const Box<D>& bounds) {
  const Vec<D> reach = bounds.lo.cwiseAbs().cwiseMax(bounds.hi.cwiseAbs());
  double value = 0, slope = 0;
  for (int j = 0; j < f.size(); ++j) {
    const double omega = f.omega().row(j).cwiseAbs().sum();
    const double arg = std::abs(f.phase()[j]) + f.omega().row(j).cwiseAbs().dot(reach.transpose());
    if (!std::isfinite(omega) || !std::isfinite(arg))
      r.fail("fourier component " + std::to_string(j) + ": its argument omega . x + b " +
             "overflows over the map bounds");
    value += std::abs(w[j]);
    slope += std::abs(w[j]) * omega;
  }
  if (!std::isfinite(2 * value) || !std::isfinite(2 * slope))
    r.fail("the fourier weights make the occupancy or its gradient overflow");
}

template <int D>
std::unique_ptr<HilbertMap<D>> decodeBody(ByteReader& r, FeatureKind kind,
                                          std::uint32_t version) {
  const HilbertMapOptions options = readOptions(r);
  if (options.features != kind)
    r.fail("the options say " + toString(options.features) + " features but the file holds " +
           toString(kind) + " features");
  Box<D> bounds;
  for (int d = 0; d < D; ++d) bounds.lo[d] = r.finite("bounds");
  for (int d = 0; d < D; ++d) bounds.hi[d] = r.finite("bounds");
  if (!(bounds.lo.array() <= bounds.hi.array()).all()) r.fail("the map bounds are inverted");
  const std::int64_t steps = r.i64("steps");
  if (steps < 0) r.fail("negative SGD step count " + std::to_string(steps));

  std::unique_ptr<FeatureMap<D>> features;
  std::uint64_t expectedWeights = 0;
  Eigen::VectorXd denseWeights;  // a version-1 grid's weights, read with its features
  switch (kind) {
    case FeatureKind::Sparse: {
      auto sparse = version == 1 ? readDenseGrid<D>(r, denseWeights)
                                 : readBlocks<D>(r, HilbertMap<D>::kBytesPerFeature);
      expectedWeights = static_cast<std::uint64_t>(sparse->size());
      features = std::move(sparse);
      break;
    }
    case FeatureKind::Fourier: {
      const double gamma = r.finite("fourier gamma");
      const std::uint64_t m = r.count("fourier component count", (D + 2) * 8, kMaxDense);
      if (m == 0) r.fail("fourier features with no components");
      checkMemory(static_cast<double>(m), (D + 2) * 8 + HilbertMap<D>::kBytesPerFeature,
                  r.name() + ": " + std::to_string(m) + " fourier components");
      PointSet<D> omega = readPoints<D>(r, m, "fourier frequency");
      Eigen::VectorXd phase(static_cast<Eigen::Index>(m));
      for (Eigen::Index i = 0; i < phase.size(); ++i) phase[i] = r.finite("fourier phase");
      features = std::make_unique<RandomFourierFeatures<D>>(omega, phase, gamma);
      expectedWeights = m;
      break;
    }
    case FeatureKind::Nystrom: {
      const double gamma = r.finite("nystrom gamma");
      const std::uint64_t m = r.count("nystrom centre count", (D + 1) * 8, kMaxNystrom);
      if (m == 0) r.fail("nystrom features with no centres");
      checkMemory(static_cast<double>(m), 5 * 8.0 * static_cast<double>(m) + (D + 1) * 8 +
                                              HilbertMap<D>::kBytesPerFeature,
                  r.name() + ": " + std::to_string(m) + " nystrom centres (M x M matrices)");
      PointSet<D> centres = readPoints<D>(r, m, "nystrom centre");
      features = std::make_unique<NystromFeatures<D>>(centres, gamma);
      expectedWeights = m;
      break;
    }
  }
  if (static_cast<std::uint64_t>(features->size()) != expectedWeights)
    r.fail("feature map size " + std::to_string(features->size()) + " disagrees with the file");
  Eigen::VectorXd weights;
  if (kind == FeatureKind::Sparse && version == 1) {
    weights = std::move(denseWeights);
  } else {
    const std::uint64_t m = r.count("weight count", 8, INT32_MAX);
    if (m != expectedWeights)
      r.fail(std::to_string(m) + " weights for " + std::to_string(expectedWeights) + " features");
    weights.resize(static_cast<Eigen::Index>(m));
    for (Eigen::Index i = 0; i < weights.size(); ++i) weights[i] = r.finite("weight");
  }
  if (r.remaining() != 0)
    r.fail(std::to_string(r.remaining()) + " unexpected bytes after the weights");
  if (kind == FeatureKind::Fourier)
    checkFourierRange(r, dynamic_cast<const RandomFourierFeatures<D>&>(*features), weights,
                      bounds);

  auto map = std::make_unique<HilbertMap<D>>(std::move(features), options, bounds);
  map->setWeights(weights);
  map->setSteps(steps);
  return map;
}

}  // namespace

template <int D>
void saveMap(const HilbertMap<D>& map, const std::string& path) {
  const std::string bytes = encodeMap(map);
  writeFileAtomic(path, bytes.data(), bytes.size());
}

MapFile loadMap(const std::string& path) { return decodeMap(readFile(path), path); }

MapFile decodeMap(std::string_view bytes, const std::string& path) {
  ByteReader head(bytes, path);
  if (bytes.size() < kHeaderBytes + kChecksumBytes) {
    if (bytes.size() >= sizeof kMagic && std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0)
      head.fail("not an sfgmp map file (bad magic)");
    head.fail("file is truncated: " + std::to_string(bytes.size()) +
              " bytes is too short for a map file");
  }
  char magic[8];
  head.raw(magic, sizeof magic, "magic");
  if (std::memcmp(magic, kMagic, sizeof magic) != 0) head.fail("not an sfgmp map file (bad magic)");
  const std::uint32_t version = head.u32("version");
  if (version == 0 || version > kVersion)
    head.fail("map format version " + std::to_string(version) +
              " is not supported (this build reads versions 1 to " + std::to_string(kVersion) +
              "; the file may come from a newer sfgmp)");
  const std::uint32_t dimension = head.u32("dimension");
  const std::uint32_t kind = head.u32("feature kind");
  const std::uint32_t reserved = head.u32("reserved");

  const std::string_view body(bytes.data(), bytes.size() - kChecksumBytes);
  ByteReader tail(bytes.substr(body.size()), path);
  if (tail.u64("checksum") != fnv1a64(body.data(), body.size()))
    head.fail("checksum mismatch: the file is truncated or corrupt");
  if (dimension != 2 && dimension != 3)
    head.fail("dimension " + std::to_string(dimension) + " is not 2 or 3");
  if (kind > 2) head.fail("unknown feature kind " + std::to_string(kind));
  // Written as 0: anything else is a file this version does not understand (and would not
  // save back as it came).
  if (reserved != 0)
    head.fail("reserved header field is " + std::to_string(reserved) + ", not 0");

  ByteReader r(body.substr(kHeaderBytes), path);
  MapFile file;
  file.dimension = static_cast<int>(dimension);
  try {
    if (dimension == 2)
      file.map2 = decodeBody<2>(r, static_cast<FeatureKind>(kind), version);
    else
      file.map3 = decodeBody<3>(r, static_cast<FeatureKind>(kind), version);
  } catch (const ResourceLimit&) {
    throw;  // the map is valid but larger than the budget: say so, not "corrupt"
  } catch (const InvalidArgument& e) {
    // Stored parameters the core rejects: the file is corrupt (or from an incompatible build).
    throw std::runtime_error(path + ": invalid map contents: " + e.what());
  }
  return file;
}

template <int D>
HilbertMap<D> loadMapAs(const std::string& path) {
  return decodeMapAs<D>(readFile(path), path);
}

template <int D>
HilbertMap<D> decodeMapAs(std::string_view bytes, const std::string& path) {
  MapFile file = decodeMap(bytes, path);
  if (file.dimension != D)
    throw std::runtime_error(path + ": the map is " + std::to_string(file.dimension) +
                             "D, expected " + std::to_string(D) + "D");
  if constexpr (D == 2)
    return std::move(*file.map2);
  else
    return std::move(*file.map3);
}

template std::string encodeMap<2>(const HilbertMap<2>&);
template std::string encodeMap<3>(const HilbertMap<3>&);
template HilbertMap<2> decodeMapAs<2>(std::string_view, const std::string&);
template HilbertMap<3> decodeMapAs<3>(std::string_view, const std::string&);
template void saveMap<2>(const HilbertMap<2>&, const std::string&);
template void saveMap<3>(const HilbertMap<3>&, const std::string&);
template HilbertMap<2> loadMapAs<2>(const std::string&);
template HilbertMap<3> loadMapAs<3>(const std::string&);

}  // namespace sfgmp::io
