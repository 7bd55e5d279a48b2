/// \file test_map_file.cpp
/// \brief Map files: exact round trips for every feature kind in 2D and 3D; truncated,
/// corrupt, foreign and garbage-size files rejected with a message naming the file.

#include "sfgmp/io/map_file.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <random>

namespace sfgmp::io {
namespace {

// Points in a 4 m box, occupied inside a ball of radius 1 around the centre.
template <int D>
LabelledPoints<D> ballWorld(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-2, 2);
  LabelledPoints<D> data;
  data.points.resize(n, D);
  data.labels.resize(n);
  data.scan.resize(n);
  for (int i = 0; i < n; ++i) {
    for (int d = 0; d < D; ++d) data.points(i, d) = u(rng);
    data.labels[i] = data.points.row(i).norm() < 1.0 ? 1 : 0;
    data.scan[i] = i / 10;
  }
  return data;
}

template <int D>
HilbertMap<D> fitted(FeatureKind kind) {
  HilbertMapOptions o;
  o.features = kind;
  o.spacing = 0.5;
  o.gamma = 4.0;
  o.components = 48;
  o.margin = 0.5;
  o.epochs = 1;
  o.seed = 11;
  o.l1 = 1e-7;
  return HilbertMap<D>::fit(ballWorld<D>(400, 3), o);
}

bool sameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

template <int D>
void expectSameMap(const HilbertMap<D>& a, const HilbertMap<D>& b) {
  ASSERT_EQ(a.features().kind(), b.features().kind());
  ASSERT_EQ(a.features().size(), b.features().size());
  EXPECT_EQ(a.features().gamma(), b.features().gamma());
  ASSERT_EQ(a.weights().size(), b.weights().size());
  for (Eigen::Index i = 0; i < a.weights().size(); ++i)
    ASSERT_TRUE(sameBits(a.weights()[i], b.weights()[i])) << i;
  EXPECT_EQ(a.steps(), b.steps());
  EXPECT_EQ(a.bounds().lo, b.bounds().lo);
  EXPECT_EQ(a.bounds().hi, b.bounds().hi);
  const HilbertMapOptions &oa = a.options(), &ob = b.options();
  EXPECT_EQ(oa.features, ob.features);
  EXPECT_EQ(oa.gamma, ob.gamma);
  EXPECT_EQ(oa.spacing, ob.spacing);
  EXPECT_EQ(oa.cutoff, ob.cutoff);
  EXPECT_EQ(oa.components, ob.components);
  EXPECT_EQ(oa.centres, ob.centres);
  EXPECT_EQ(oa.margin, ob.margin);
  EXPECT_EQ(oa.l2, ob.l2);
  EXPECT_EQ(oa.l1, ob.l1);
  EXPECT_EQ(oa.learningRate, ob.learningRate);
  EXPECT_EQ(oa.decaySteps, ob.decaySteps);
  EXPECT_EQ(oa.decayPower, ob.decayPower);
  EXPECT_EQ(oa.epochs, ob.epochs);
  EXPECT_EQ(oa.seed, ob.seed);
  switch (a.features().kind()) {
    case FeatureKind::Sparse: {
      const auto& fa = dynamic_cast<const SparseFeatures<D>&>(a.features());
      const auto& fb = dynamic_cast<const SparseFeatures<D>&>(b.features());
      EXPECT_EQ(fa.origin(), fb.origin());
      EXPECT_EQ(fa.counts(), fb.counts());
      EXPECT_EQ(fa.spacing(), fb.spacing());
      EXPECT_EQ(fa.cutoff(), fb.cutoff());
      break;
    }
    case FeatureKind::Fourier: {
      const auto& fa = dynamic_cast<const RandomFourierFeatures<D>&>(a.features());
      const auto& fb = dynamic_cast<const RandomFourierFeatures<D>&>(b.features());
      EXPECT_EQ(fa.omega(), fb.omega());
      EXPECT_EQ(fa.phase(), fb.phase());
      break;
    }
    case FeatureKind::Nystrom: {
      const auto& fa = dynamic_cast<const NystromFeatures<D>&>(a.features());
      const auto& fb = dynamic_cast<const NystromFeatures<D>&>(b.features());
      EXPECT_EQ(fa.centres(), fb.centres());
      EXPECT_EQ(fa.normalisation(), fb.normalisation());  // recomputed deterministically
      break;
    }
  }
  // The field itself: bit-identical occupancy and gradient everywhere we look.
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(-2.5, 2.5);
  for (int k = 0; k < 200; ++k) {
    Vec<D> x;
    for (int d = 0; d < D; ++d) x[d] = u(rng);
    Vec<D> ga, gb;
    const double pa = a.occupancy(x, ga), pb = b.occupancy(x, gb);
    ASSERT_TRUE(sameBits(pa, pb)) << pa << " vs " << pb;
    for (int d = 0; d < D; ++d) ASSERT_TRUE(sameBits(ga[d], gb[d]));
  }
}

class MapFileRoundTrip : public ::testing::TestWithParam<FeatureKind> {};

TEST_P(MapFileRoundTrip, Exact2D) {
  test::TempDir dir;
  const HilbertMap<2> map = fitted<2>(GetParam());
  ASSERT_GT(map.steps(), 0);
  const std::string path = dir.file("map.hmap");
  saveMap(map, path);
  const MapFile file = loadMap(path);
  ASSERT_EQ(file.dimension, 2);
  ASSERT_TRUE(file.map2);
  EXPECT_FALSE(file.map3);
  expectSameMap(map, *file.map2);
  expectSameMap(map, loadMapAs<2>(path));
}

TEST_P(MapFileRoundTrip, Exact3D) {
  test::TempDir dir;
  const HilbertMap<3> map = fitted<3>(GetParam());
  const std::string path = dir.file("map3.hmap");
  saveMap(map, path);
  const MapFile file = loadMap(path);
  ASSERT_EQ(file.dimension, 3);
  ASSERT_TRUE(file.map3);
  expectSameMap(map, *file.map3);
  try {
    loadMapAs<2>(path);
    FAIL() << "a 3D map loaded as 2D";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("3D"), std::string::npos);
  }
}

TEST_P(MapFileRoundTrip, TruncatedAndBitFlippedFilesAreRejected) {
  test::TempDir dir;
  const std::string good = dir.file("good.hmap");
  saveMap(fitted<2>(GetParam()), good);
  const std::string bytes = test::readBytes(good);
  const std::string bad = dir.file("bad.hmap");
  for (std::size_t n :
       test::cutPoints(bytes.size(), std::max<std::size_t>(1, bytes.size() / 150))) {
    test::writeBytes(bad, bytes.substr(0, n));
    try {
      loadMap(bad);
      FAIL() << "a file cut at " << n << " of " << bytes.size() << " bytes was accepted";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
    }
  }
  std::mt19937 rng(17);
  for (int k = 0; k < 200; ++k) {
    std::string flipped = bytes;
    const std::size_t at = rng() % bytes.size();
    flipped[at] = static_cast<char>(flipped[at] ^ (1 << (rng() % 8)));
    test::writeBytes(bad, flipped);
    try {
      loadMap(bad);
      FAIL() << "a bit flip at byte " << at << " was accepted";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
    }
  }
}

INSTANTIATE_TEST_SUITE_P(AllFeatures, MapFileRoundTrip,
                         ::testing::Values(FeatureKind::Sparse, FeatureKind::Fourier,
                                           FeatureKind::Nystrom),
                         [](const auto& info) { return toString(info.param); });

std::string loadError(const std::string& path) {
  try {
    loadMap(path);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(MapFile, ForeignNewerAndMissingFiles) {
  test::TempDir dir;
  const std::string path = dir.file("m.hmap");
  saveMap(fitted<2>(FeatureKind::Fourier), path);
  const std::string bytes = test::readBytes(path);

  std::string newer = bytes;
  newer[8] = 9;  // version 9
  test::fixChecksum(newer);
  test::writeBytes(path, newer);
  EXPECT_NE(loadError(path).find("version 9 is not supported"), std::string::npos)
      << loadError(path);

  // A non-zero reserved header field (found by fuzz_map: it loaded, then saved differently).
  std::string reserved = bytes;
  reserved[23] = 1;
  test::fixChecksum(reserved);
  test::writeBytes(path, reserved);
  EXPECT_NE(loadError(path).find("reserved header field is 16777216, not 0"), std::string::npos)
      << loadError(path);

  test::writeBytes(path, "P6 this is not a map at all, not even close to one....");
  EXPECT_NE(loadError(path).find("bad magic"), std::string::npos) << loadError(path);

  test::writeBytes(path, "");
  EXPECT_NE(loadError(path).find("truncated"), std::string::npos) << loadError(path);

  EXPECT_NE(loadError(dir.file("absent.hmap")).find("absent.hmap"), std::string::npos);
}

TEST(MapFile, GarbageSizesWithValidChecksumAreRejected) {
  test::TempDir dir;
  const std::string path = dir.file("m.hmap");
  saveMap(fitted<2>(FeatureKind::Fourier), path);
  const std::string bytes = test::readBytes(path);
  // Fourier block: header 24, options 96, bounds 32, steps 8, gamma 8, then u64 M.
  const std::size_t countAt = 24 + 96 + 32 + 8 + 8;
  std::uint64_t m = 0;
  for (int i = 0; i < 8; ++i)
    m |= std::uint64_t(static_cast<unsigned char>(bytes[countAt + static_cast<std::size_t>(i)]))
         << (8 * i);
  ASSERT_EQ(m, 48u) << "the test's idea of the layout is off";
  for (const std::uint64_t garbage :
       {std::uint64_t(1) << 62, std::uint64_t(1) << 23, std::uint64_t(49)}) {
    std::string b = bytes;
    for (int i = 0; i < 8; ++i)
      b[countAt + static_cast<std::size_t>(i)] = static_cast<char>((garbage >> (8 * i)) & 0xff);
    test::fixChecksum(b);
    test::writeBytes(path, b);
    const std::string msg = loadError(path);
    EXPECT_NE(msg.find(path), std::string::npos) << msg;
    EXPECT_FALSE(msg.empty());
  }
  // A feature kind the options disagree with.
  std::string b = bytes;
  b[16] = 0;  // header says sparse, options say fourier
  test::fixChecksum(b);
  test::writeBytes(path, b);
  EXPECT_NE(loadError(path).find("features"), std::string::npos) << loadError(path);
}

TEST(MapFile, SaveIsAtomicAndNamesThePath) {
  test::TempDir dir;
  const HilbertMap<2> map = fitted<2>(FeatureKind::Sparse);
  const std::string path = dir.file("m.hmap");
  saveMap(map, path);
  saveMap(map, path);  // overwrite in place
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir.path())) (void)e, ++files;
  EXPECT_EQ(files, 1);
  try {
    saveMap(map, dir.file("missing/m.hmap"));
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("missing/m.hmap"), std::string::npos);
  }
}

}  // namespace
}  // namespace sfgmp::io
