/// \file test_memory_limits.cpp
/// \brief Every reader of sfgmp::io and every feature builder checks the sizes it reads against
/// the memory budget before allocating: under a budget too small, ResourceLimit names the input
/// (the file, or the option), the size and the budget; with room enough, the same input works.

#include "sfgmp/io/carmen.hpp"
#include "sfgmp/io/dataset_file.hpp"
#include "sfgmp/io/map_file.hpp"
#include "sfgmp/memory_budget.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

namespace sfgmp::io {
namespace {

using test::TempDir;

// The message of the ResourceLimit `f` throws (fails the test when it throws nothing).
template <class F>
std::string limitMessage(F&& f) {
  try {
    f();
  } catch (const ResourceLimit& e) {
    return e.what();
  }
  ADD_FAILURE() << "no ResourceLimit thrown";
  return {};
}

void expectNames(const std::string& message, std::initializer_list<const char*> parts) {
  for (const char* p : parts) EXPECT_NE(message.find(p), std::string::npos) << p << " in " << message;
}

LabelledPoints<2> grid(int n) {
  LabelledPoints<2> data;
  data.resize(n);
  for (int i = 0; i < n; ++i) {
    data.points(i, 0) = 0.01 * (i % 100);
    data.points(i, 1) = 0.01 * (i / 100);
    data.labels[i] = i % 3 == 0;
    data.scan[i] = i / 10;
  }
  return data;
}

TEST(MemoryLimits, MapFileWeightsAreCheckedBeyondTheFileSize) {
  TempDir dir;
  const std::string path = dir.file("m.hmap");
  HilbertMapOptions o;
  o.epochs = 1;
  saveMap(HilbertMap<2>::fit(grid(400), o), path);
  const auto bytes = static_cast<std::uint64_t>(std::filesystem::file_size(path));
  {
    // Room for the file, not for the map it decodes to (its blocks' weights and per-feature
    // state, three times the weights).
    ScopedMemoryBudget budget(2 * bytes);
    expectNames(limitMessage([&] { loadMap(path); }),
                {"m.hmap", "sparse feature blocks", "memory budget"});
  }
  {
    ScopedMemoryBudget budget(bytes / 2);
    expectNames(limitMessage([&] { loadMap(path); }), {"m.hmap", "the file's bytes"});
  }
  ScopedMemoryBudget budget(8 * bytes);
  EXPECT_EQ(loadMap(path).dimension, 2);
}

TEST(MemoryLimits, NativeAndCsvDatasets) {
  TempDir dir;
  const int n = 5000;
  saveDataset(grid(n), dir.file("d.hds"));
  saveDataset(grid(n), dir.file("d.csv"));
  {
    // The file holds 21 bytes per point, the dataset needs 24.
    ScopedMemoryBudget budget(22 * n + 64);
    expectNames(limitMessage([&] { loadDataset<2>(dir.file("d.hds")); }),
                {"d.hds", "5000 points", "memory budget"});
  }
  {
    ScopedMemoryBudget budget(24 * 1000);
    expectNames(limitMessage([&] { loadDataset<2>(dir.file("d.csv")); }),
                {"d.csv:", "the CSV rows read so far", "memory budget"});
  }
  ScopedMemoryBudget budget(24 * 8 * n);
  EXPECT_EQ(loadDataset<2>(dir.file("d.hds")).size(), n);
  EXPECT_EQ(loadDataset<2>(dir.file("d.csv")).size(), n);
}

TEST(MemoryLimits, CarmenScansAreCheckedAsTheyAccumulate) {
  std::ostringstream log;
  for (int s = 0; s < 2000; ++s) {
    log << "FLASER 180";
    for (int i = 0; i < 180; ++i) log << " 2.5";
    log << " 0 0 0 0 0 0 " << s << " host " << s << "\n";
  }
  const std::string text = log.str();
  {
    ScopedMemoryBudget budget(1 << 20);
    std::istringstream in(text);
    expectNames(limitMessage([&] { readCarmenLog(in, "big.log"); }),
                {"big.log:", "the scans read so far", "memory budget"});
  }
  std::istringstream in(text);
  EXPECT_EQ(readCarmenLog(in, "big.log").scans.size(), 2000u);
}

LabelledPoints<2> square(double side) {
  LabelledPoints<2> data;
  data.resize(4);
  data.points << 0, 0, side, 0, 0, side, side, side;
  data.labels << 1, 0, 0, 1;
  data.scan.setConstant(-1);
  return data;
}

TEST(MemoryLimits, FeatureBuildersNameTheOptionAndTheMemory) {
  ScopedMemoryBudget scoped(1ull << 30);
  HilbertMapOptions o = HilbertMapOptions::defaultsFor(FeatureKind::Fourier);
  o.components = 200000000;
  // Frequencies, weights and the SGD's 1024-row feature block: ~8 KiB per component.
  expectNames(limitMessage([&] { HilbertMap<2>::fit(square(10), o); }),
              {"option components = 200000000", "fourier", "TiB", "memory budget of 1 GiB"});
  o = HilbertMapOptions::defaultsFor(FeatureKind::Nystrom);
  o.components = 100000;  // K_mm alone is 80 GB
  expectNames(limitMessage([&] { HilbertMap<2>::fit(square(10), o); }),
              {"option components = 100000", "nystrom", "memory budget of 1 GiB"});
  // Sparse features take memory where the data are: a 10 m wall sampled every 5 mm, on a 1 mm
  // lattice, reaches ~2500 blocks of 64 features (~4 MB) against a budget of 1 MiB.
  LabelledPoints<2> wall;
  wall.resize(2000);
  for (Eigen::Index i = 0; i < wall.size(); ++i) {
    wall.points.row(i) << 0.005 * static_cast<double>(i), 1.0;
    wall.labels[i] = static_cast<int>(i % 2);
  }
  wall.scan.setConstant(-1);
  o = HilbertMapOptions{};
  o.spacing = 1e-3;
  o.gamma = HilbertMapOptions::defaultGammaFor(o.spacing);
  {
    ScopedMemoryBudget small(1 << 20);
    expectNames(limitMessage([&] { HilbertMap<2>::fit(wall, o); }),
                {"option spacing = 0.001 m", "sparse features for 2000 points",
                 "memory budget of 1 MiB"});
  }
  // Built directly (as from Python), the feature maps and the map check too.
  expectNames(limitMessage([] { RandomFourierFeatures<3>(200000000, 1.0, 0); }),
              {"fourier features: components = 200000000"});
  // Under a budget large enough, the same options work.
  o.spacing = 0.5;
  EXPECT_GT(HilbertMap<2>::fit(square(10), o).features().size(), 0);
}

TEST(MemoryLimits, ScansToPointsChecksTheFreePointDensity) {
  LaserScan scan;
  scan.ranges = {3.0, 4.0};
  scan.angles = {0.0, 0.1};
  ScanSamplingOptions o;
  o.freePerMetre = 1e15;  // 7e15 free points: neither an integer overflow nor an allocation
  expectNames(limitMessage([&] { scansToPoints({scan}, o); }),
              {"scansToPoints", "freePerMetre", "memory budget"});
  o.freePerMetre = 2;
  o.surfaceFreeDepth = 0;  // the reference sampling: exact counts
  EXPECT_EQ(scansToPoints({scan}, o).size(), 2 + 6 + 8);
}

}  // namespace
}  // namespace sfgmp::io
