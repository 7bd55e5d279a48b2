/// \file test_map_file.cpp
/// \brief Map files: exact round trips for every feature kind in 2D and 3D; truncated,
/// corrupt, foreign and garbage-size files rejected with a message naming the file.

#include "sfgmp/io/map_file.hpp"
#include "sfgmp/memory_budget.hpp"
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
      EXPECT_EQ(fa.blocks(), fb.blocks());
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

// Every centre method is stored and read back: `sfgmp fit --features fourier | nystrom` picks
// NystromCentres::Random by default, which the reader once refused ("unknown Nystrom centre
// method 2").
TEST(MapFile, EveryNystromCentreMethodRoundTrips) {
  test::TempDir dir;
  for (const NystromCentres c :
       {NystromCentres::KMeans, NystromCentres::Grid, NystromCentres::Random,
        NystromCentres::Greedy, NystromCentres::Supervised}) {
    for (const FeatureKind kind : {FeatureKind::Fourier, FeatureKind::Nystrom}) {
      HilbertMapOptions o;
      o.features = kind;
      o.gamma = 4.0;
      o.components = 24;
      o.epochs = 1;
      o.centres = c;
      const HilbertMap<2> map = HilbertMap<2>::fit(ballWorld<2>(200, 5), o);
      const std::string path = dir.file("centres.hmap");
      saveMap(map, path);
      const HilbertMap<2> back = loadMapAs<2>(path);
      EXPECT_EQ(back.options().centres, c);
      expectSameMap(map, back);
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

// Finite frequencies and weights that still overflow the occupancy over the map's bounds
// (cos(inf) is NaN: fuzz_map found a Fourier map answering NaN) are rejected when loading.
TEST(MapFile, FourierMapsWhoseQueriesWouldOverflowAreRejected) {
  test::TempDir dir;
  const std::string path = dir.file("m.hmap");
  const HilbertMap<2> map = fitted<2>(FeatureKind::Fourier);
  ASSERT_GT(map.bounds().hi[0], 1.1);  // the ball world spans [-2, 2]^2
  saveMap(map, path);
  const std::string bytes = test::readBytes(path);
  const std::size_t omegaAt = 24 + 96 + 32 + 8 + 8 + 8;  // after the u64 M (48)
  const std::size_t weightsAt = omegaAt + 48 * 2 * 8 + 48 * 8 + 8;
  auto put = [](std::string& b, std::size_t at, double v) {
    std::uint64_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    for (int i = 0; i < 8; ++i)
      b[at + static_cast<std::size_t>(i)] = static_cast<char>((bits >> (8 * i)) & 0xff);
  };
  {  // omega_0 = (1.7e308, .): omega . x overflows at x_0 > 1.1
    std::string b = bytes;
    put(b, omegaAt, 1.7e308);
    test::fixChecksum(b);
    test::writeBytes(path, b);
    const std::string msg = loadError(path);
    EXPECT_NE(msg.find(path), std::string::npos) << msg;
    EXPECT_NE(msg.find("fourier component 0"), std::string::npos) << msg;
  }
  {  // w_0 = w_1 = 1e308: their sum overflows
    std::string b = bytes;
    put(b, weightsAt, 1e308);
    put(b, weightsAt + 8, 1e308);
    test::fixChecksum(b);
    test::writeBytes(path, b);
    const std::string msg = loadError(path);
    EXPECT_NE(msg.find(path), std::string::npos) << msg;
    EXPECT_NE(msg.find("overflow"), std::string::npos) << msg;
  }
  {  // the unchanged bytes load, and answer in [0, 1]
    test::writeBytes(path, bytes);
    const MapFile file = loadMap(path);
    ASSERT_TRUE(file.map2);
    const double p = file.map2->occupancy(Vec<2>(0.3, -0.4));
    EXPECT_GE(p, 0.0);
    EXPECT_LE(p, 1.0);
  }
}

// Little-endian bytes, written independently of io's encoder.
struct Bytes {
  std::string b;
  void u32(std::uint32_t v) { for (int i = 0; i < 4; ++i) b += static_cast<char>((v >> (8 * i)) & 0xff); }
  void u64(std::uint64_t v) { for (int i = 0; i < 8; ++i) b += static_cast<char>((v >> (8 * i)) & 0xff); }
  void f64(double v) {
    std::uint64_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    u64(bits);
  }
};

TEST(MapFile, Version1DenseGridLoadsIntoBlocksWithTheSameField) {
  // A version-1 sparse map written by hand: a 23 x 17 grid, weights non-zero in one corner.
  const double spacing = 0.2, gamma = 20.0, cutoff = 1e-3;
  const int nx = 23, ny = 17;
  const Vec<2> origin(-1.3, 0.7);
  std::vector<double> w(nx * ny, 0.0);
  std::mt19937 rng(5);
  std::normal_distribution<double> normal;
  for (int j = 0; j < nx * ny; ++j)
    if (j % nx < 9 && j / nx < 11) w[static_cast<std::size_t>(j)] = normal(rng);
  Bytes out;
  out.b = "SFGMPMAP";
  out.u32(1);
  out.u32(2);
  out.u32(0);
  out.u32(0);
  HilbertMapOptions o;
  o.spacing = spacing;
  o.gamma = gamma;
  out.u32(0);  // options: features
  out.f64(o.gamma);
  out.f64(o.spacing);
  out.f64(o.cutoff);
  out.u32(static_cast<std::uint32_t>(o.components));
  out.u32(0);
  for (double v : {o.margin, o.l2, o.l1, o.learningRate, o.decaySteps, o.decayPower}) out.f64(v);
  out.u32(static_cast<std::uint32_t>(o.epochs));
  out.u64(o.seed);
  for (double v : {origin[0], origin[1], origin[0] + nx * spacing, origin[1] + ny * spacing})
    out.f64(v);
  out.u64(1234);  // steps
  out.f64(origin[0]);
  out.f64(origin[1]);
  out.u32(nx);
  out.u32(ny);
  out.f64(spacing);
  out.f64(gamma);
  out.f64(cutoff);
  out.u64(w.size());
  for (double v : w) out.f64(v);
  out.u64(test::fnv1a64(out.b, out.b.size()));
  test::TempDir dir;
  const std::string path = dir.file("v1.hmap");
  test::writeBytes(path, out.b);

  const HilbertMap<2> map = loadMapAs<2>(path);
  EXPECT_EQ(map.steps(), 1234);
  const auto& f = dynamic_cast<const SparseFeatures<2>&>(map.features());
  EXPECT_EQ(f.blocks().size(), 4u);  // nodes 0..8 x 0..10 lie in 2 x 2 blocks
  std::uniform_real_distribution<double> ux(origin[0] - 0.5, origin[0] + nx * spacing + 0.5),
      uy(origin[1] - 0.5, origin[1] + ny * spacing + 0.5);
  for (int k = 0; k < 300; ++k) {
    const Vec<2> x(ux(rng), uy(rng));
    double z = 0;  // the dense grid's field, by brute force over its nodes
    for (int j = 0; j < nx * ny; ++j) {
      const Vec<2> c = origin + spacing * Vec<2>(j % nx, j / nx);
      const double kv = std::exp(-gamma * (x - c).squaredNorm());
      if (kv > cutoff) z += w[static_cast<std::size_t>(j)] * (kv - cutoff) / (1 - cutoff);
    }
    EXPECT_NEAR(map.logit(x), z, 1e-12 * (1 + std::abs(z)));
  }
  // Saved again, it is a version-2 file with the same field.
  const std::string again = dir.file("v2.hmap");
  saveMap(map, again);
  EXPECT_EQ(static_cast<unsigned char>(test::readBytes(again)[8]), 2);
  expectSameMap(map, loadMapAs<2>(again));
}

TEST(MapFile, MapsLargerThanTheMemoryBudgetAreRefusedBeforeLoading) {
  test::TempDir dir;
  const std::string path = dir.file("m.hmap");
  saveMap(fitted<3>(FeatureKind::Sparse), path);
  ScopedMemoryBudget budget(1024);
  try {
    loadMap(path);
    FAIL() << "loaded past the budget";
  } catch (const ResourceLimit& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("memory budget"), std::string::npos) << e.what();
  }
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
