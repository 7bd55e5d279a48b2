/// \file test_dataset_file.cpp
/// \brief Native and CSV dataset files: exact round trips, truncated / corrupt files, CSV rules.

#include "sfgmp/io/atomic_file.hpp"
#include "sfgmp/io/dataset_file.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <sstream>

namespace sfgmp::io {
namespace {

using test::errorOf;

template <int D>
LabelledPoints<D> randomData(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-50, 50);
  LabelledPoints<D> data;
  data.points.resize(n, D);
  data.labels.resize(n);
  data.scan.resize(n);
  for (int i = 0; i < n; ++i) {
    for (int d = 0; d < D; ++d) data.points(i, d) = u(rng);
    data.labels[i] = static_cast<int>(rng() % 2);
    data.scan[i] = static_cast<int>(rng() % 7) - 1;
  }
  if (n > 3) {  // awkward values must survive exactly
    data.points(0, 0) = 0.1;
    data.points(1, 0) = -0.0;
    data.points(2, 0) = 1e-300;
    data.points(3, D - 1) = std::nextafter(1.0, 2.0);
    data.scan[3] = std::numeric_limits<int>::max();
  }
  return data;
}

template <int D>
void expectIdentical(const LabelledPoints<D>& a, const LabelledPoints<D>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (Eigen::Index i = 0; i < a.size(); ++i) {
    for (int d = 0; d < D; ++d) {
      const double x = a.points(i, d), y = b.points(i, d);
      EXPECT_EQ(std::memcmp(&x, &y, sizeof x), 0)
          << "point " << i << " axis " << d << ": " << x << " vs " << y;
    }
    EXPECT_EQ(a.labels[i], b.labels[i]) << i;
    EXPECT_EQ(a.scan[i], b.scan[i]) << i;
  }
}

template <int D>
void roundTrip(const std::string& name) {
  test::TempDir dir;
  const LabelledPoints<D> data = randomData<D>(500, 7 + D);
  const std::string path = dir.file(name);
  saveDataset(data, path);
  EXPECT_EQ(datasetDimension(path), D);
  expectIdentical(data, loadDataset<D>(path));
}

TEST(DatasetFile, NativeRoundTripIsExact2D) { roundTrip<2>("train.hds"); }
TEST(DatasetFile, NativeRoundTripIsExact3D) { roundTrip<3>("train.hds"); }
TEST(DatasetFile, CsvRoundTripIsExact2D) { roundTrip<2>("train.csv"); }
TEST(DatasetFile, CsvRoundTripIsExact3D) { roundTrip<3>("train.CSV"); }

TEST(DatasetFile, FormatFollowsExtensionAndContent) {
  test::TempDir dir;
  const LabelledPoints<2> data = randomData<2>(10, 1);
  saveDataset(data, dir.file("a.hds"));
  saveDataset(data, dir.file("b.csv"));
  EXPECT_EQ(test::readBytes(dir.file("a.hds")).substr(0, 8), "SFGMPHDS");
  EXPECT_EQ(test::readBytes(dir.file("b.csv")).substr(0, 15), "x,y,label,scan\n");
  EXPECT_EQ(detectDatasetFormat(dir.file("a.hds")), DatasetFormat::Native);
  EXPECT_EQ(detectDatasetFormat(dir.file("b.csv")), DatasetFormat::Csv);
  // By content, whatever the name says.
  std::filesystem::copy_file(dir.file("a.hds"), dir.file("a.dat"));
  std::filesystem::copy_file(dir.file("b.csv"), dir.file("b.txt"));
  expectIdentical(data, loadDataset<2>(dir.file("a.dat")));
  expectIdentical(data, loadDataset<2>(dir.file("b.txt")));
  // Native file size is exactly header + records + checksum.
  EXPECT_EQ(test::readBytes(dir.file("a.hds")).size(), 32u + 10u * (16 + 5) + 8u);
}

TEST(DatasetFile, WrongDimensionIsNamed) {
  test::TempDir dir;
  saveDataset(randomData<3>(5, 2), dir.file("d3.hds"));
  saveDataset(randomData<3>(5, 2), dir.file("d3.csv"));
  for (const std::string name : {"d3.hds", "d3.csv"}) {
    const std::string msg = errorOf([&] { loadDataset<2>(dir.file(name)); });
    EXPECT_NE(msg.find(dir.file(name)), std::string::npos) << msg;
    EXPECT_NE(msg.find("expected 2"), std::string::npos) << msg;
  }
}

TEST(DatasetFile, TruncatedAndCorruptNativeFilesAreRejected) {
  test::TempDir dir;
  const std::string good = dir.file("good.hds");
  saveDataset(randomData<2>(200, 3), good);
  const std::string bytes = test::readBytes(good);
  const std::string bad = dir.file("bad.hds");
  for (std::size_t n : test::cutPoints(bytes.size(), 7)) {
    test::writeBytes(bad, bytes.substr(0, n));
    const std::string msg = errorOf([&] { loadDataset<2>(bad); });
    EXPECT_NE(msg.find(bad), std::string::npos) << "cut at " << n << ": '" << msg << "'";
  }
  std::mt19937 rng(5);
  for (int k = 0; k < 300; ++k) {
    std::string flipped = bytes;
    const std::size_t at = rng() % bytes.size();
    flipped[at] = static_cast<char>(flipped[at] ^ (1 << (rng() % 8)));
    test::writeBytes(bad, flipped);
    const std::string msg = errorOf([&] { loadDataset<2>(bad); });
    EXPECT_NE(msg.find(bad), std::string::npos) << "flip at " << at << ": '" << msg << "'";
  }
}

TEST(DatasetFile, GarbageCountIsRejectedBeforeAllocating) {
  test::TempDir dir;
  const std::string path = dir.file("huge.hds");
  saveDataset(randomData<3>(4, 3), path);
  std::string bytes = test::readBytes(path);
  const std::uint64_t huge = std::uint64_t(1) << 60;
  for (int i = 0; i < 8; ++i)
    bytes[16 + static_cast<std::size_t>(i)] = static_cast<char>((huge >> (8 * i)) & 0xff);
  test::fixChecksum(bytes);  // even with a valid checksum
  test::writeBytes(path, bytes);
  const std::string msg = errorOf([&] { loadDataset<3>(path); });
  EXPECT_NE(msg.find("does not match its header"), std::string::npos) << msg;
  // A label outside {0, 1} with a valid checksum.
  saveDataset(randomData<2>(4, 3), path);
  bytes = test::readBytes(path);
  bytes[32 + 4 * 16 + 1] = 7;
  test::fixChecksum(bytes);
  test::writeBytes(path, bytes);
  EXPECT_NE(errorOf([&] { loadDataset<2>(path); }).find("label 7"), std::string::npos);
  // A newer version.
  saveDataset(randomData<2>(4, 3), path);
  bytes = test::readBytes(path);
  bytes[8] = 3;
  test::fixChecksum(bytes);
  test::writeBytes(path, bytes);
  EXPECT_NE(errorOf([&] { loadDataset<2>(path); }).find("version 3 is not supported"),
            std::string::npos);
}

TEST(DatasetFile, ResolutionRoundTripsAndVersion1FilesStillLoad) {
  test::TempDir dir;
  LabelledPoints<3> data = randomData<3>(7, 5);
  data.resolution = 0.2;
  for (const char* name : {"r.hds", "r.csv"}) {
    saveDataset(data, dir.file(name));
    const LabelledPoints<3> back = loadDataset<3>(dir.file(name));
    EXPECT_EQ(back.resolution, 0.2) << name;
    EXPECT_EQ(back.points, data.points) << name;
  }
  EXPECT_EQ(test::readBytes(dir.file("r.csv")).rfind("# resolution: 0.2\n", 0), 0u);
  // A version-1 file: the same bytes without the resolution field.
  std::string v2 = test::readBytes(dir.file("r.hds"));
  std::string v1 = v2.substr(0, 24) + v2.substr(32);
  v1[8] = 1;
  test::fixChecksum(v1);
  test::writeBytes(dir.file("v1.hds"), v1);
  const LabelledPoints<3> old = loadDataset<3>(dir.file("v1.hds"));
  EXPECT_EQ(old.resolution, 0.0);
  EXPECT_EQ(old.points, data.points);
  EXPECT_EQ(old.labels, data.labels);
  EXPECT_EQ(datasetDimension(dir.file("v1.hds")), 3);
  // A negative resolution is rejected, naming the file.
  std::string bad = v2;
  const double negative = -1.0;
  std::memcpy(&bad[24], &negative, 8);
  test::fixChecksum(bad);
  test::writeBytes(dir.file("bad.hds"), bad);
  const std::string msg = errorOf([&] { loadDataset<3>(dir.file("bad.hds")); });
  EXPECT_NE(msg.find("resolution"), std::string::npos) << msg;
  EXPECT_NE(msg.find("bad.hds"), std::string::npos) << msg;
}

TEST(DatasetFile, CsvColumnsByNameWithExtrasAndMinusOneLabels) {
  const std::string text =
      "\xEF\xBB\xBF# exported elsewhere\n"
      "Label, intensity ,Y,x,scan\r\n"
      "1,0.5,2.5,1.5,4\r\n"
      "\n"
      "-1,7,\"-3\",4e-1,5\n"
      "0,\"a, quoted, field\",1,2,-1\n"
      "# trailing comment\n";
  std::istringstream in(text);
  const LabelledPoints<2> d = readDatasetCsv<2>(in, "ext.csv");
  ASSERT_EQ(d.size(), 3);
  EXPECT_EQ(d.points(0, 0), 1.5);
  EXPECT_EQ(d.points(0, 1), 2.5);
  EXPECT_EQ(d.points(1, 0), 0.4);
  EXPECT_EQ(d.points(1, 1), -3.0);
  EXPECT_EQ(d.labels, (Eigen::VectorXi(3) << 1, 0, 0).finished());
  EXPECT_EQ(d.scan, (Eigen::VectorXi(3) << 4, 5, -1).finished());
  // Without a scan column, scan ids are -1; 3D needs z.
  std::istringstream in2("x,y,z,label\n1,2,3,1\n");
  const LabelledPoints<3> d3 = readDatasetCsv<3>(in2, "p.csv");
  ASSERT_EQ(d3.size(), 1);
  EXPECT_EQ(d3.points(0, 2), 3.0);
  EXPECT_EQ(d3.scan[0], -1);
}

TEST(DatasetFile, CsvBadRowsNameFileAndLine) {
  struct Case {
    std::string text, expect;
  };
  const std::vector<Case> cases = {
      {"x,y,label\n1,2,1\n1,abc,0\n", "bad.csv:3: column y is not a finite number: 'abc'"},
      {"x,y,label\n1,2,1\nnan,2,0\n", "bad.csv:3: column x"},
      {"x,y,label\n1,2,1\n1,inf,0\n", "bad.csv:3: column y"},
      {"x,y,label\n1,2,2\n", "bad.csv:2: label must be 1"},
      {"x,y,label\n1,2,1\n1,2\n", "bad.csv:3: expected 3 fields"},
      {"x,y,label\n1,2,1,4\n", "bad.csv:2: expected 3 fields"},
      {"x,y,label,scan\n1,2,1,1.5\n", "bad.csv:2: scan must be an integer"},
      {"x,y,label\n1,\"2,1\n", "bad.csv:2: unterminated quote"},
      {"a,b,c\n1,2,3\n", "bad.csv:1: the CSV header must name"},
      {"x,x,y,label\n", "bad.csv:1: column 'x' appears twice"},
      {"", "bad.csv: empty CSV file"},
  };
  for (const Case& c : cases) {
    std::istringstream in(c.text);
    const std::string msg = errorOf([&] { readDatasetCsv<2>(in, "bad.csv"); });
    EXPECT_NE(msg.find(c.expect), std::string::npos) << c.text << " -> " << msg;
  }
}

TEST(DatasetFile, InvalidDataIsNotWritten) {
  test::TempDir dir;
  LabelledPoints<2> data = randomData<2>(5, 1);
  data.labels[2] = 5;
  EXPECT_THROW(saveDataset(data, dir.file("x.hds")), InvalidArgument);
  data = randomData<2>(5, 1);
  data.points(1, 1) = NAN;
  EXPECT_THROW(saveDataset(data, dir.file("x.csv")), InvalidArgument);
  EXPECT_TRUE(std::filesystem::is_empty(dir.path()));
}

TEST(DatasetFile, MissingAndForeignFiles) {
  test::TempDir dir;
  EXPECT_NE(errorOf([&] { loadDataset<2>(dir.file("none.hds")); }).find("none.hds"),
            std::string::npos);
  test::writeBytes(dir.file("bin.dat"), std::string("\x01\x02\x00\x03", 4));
  EXPECT_NE(errorOf([&] { loadDataset<2>(dir.file("bin.dat")); }).find("neither"),
            std::string::npos);
  EXPECT_NE(
      errorOf([&] { datasetDimension(dir.path().string()); }).find("not a readable regular file"),
      std::string::npos);
}

TEST(AtomicFile, ReplacesWholeOrNothing) {
  test::TempDir dir;
  const std::string path = dir.file("out.bin");
  writeFileAtomic(path, std::string_view("old contents"));
  EXPECT_EQ(test::readBytes(path), "old contents");
  // A producer that fails half-way leaves the old file and no temporary file.
  EXPECT_THROW(writeFileAtomic(path,
                               [](std::ostream& out) {
                                 out << "half";
                                 throw std::runtime_error("producer failed");
                               }),
               std::runtime_error);
  EXPECT_EQ(test::readBytes(path), "old contents");
  {
    AtomicFileWriter w(path);
    w.write(std::string_view("never committed"));
  }
  EXPECT_EQ(test::readBytes(path), "old contents");
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir.path())) (void)e, ++files;
  EXPECT_EQ(files, 1);
  // Large writes go through too.
  const std::string big(3u << 20, 'x');
  writeFileAtomic(path, big);
  EXPECT_EQ(test::readBytes(path), big);
  EXPECT_EQ(readFile(path), big);
}

TEST(AtomicFile, ErrorsNameThePath) {
  test::TempDir dir;
  const std::string missing = dir.file("no/such/folder/out.bin");
  EXPECT_NE(errorOf([&] { writeFileAtomic(missing, std::string_view("x")); }).find(missing),
            std::string::npos);
  EXPECT_NE(errorOf([&] {
              writeFileAtomic(dir.path().string(), std::string_view("x"));
            }).find("directory"),
            std::string::npos);
  EXPECT_NE(errorOf([&] { readFile(dir.file("absent")); }).find("absent"), std::string::npos);
  EXPECT_NE(errorOf([&] { readFile(dir.path().string()); }).find("not a regular file"),
            std::string::npos);
}

}  // namespace
}  // namespace sfgmp::io
