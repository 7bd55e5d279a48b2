/// \file dataset_file.cpp
/// \brief Native (.hds) and CSV dataset files; see dataset_file.hpp for the formats.

#include "sfgmp/io/dataset_file.hpp"

#include "sfgmp/io/binary.hpp"
#include "sfgmp/io/atomic_file.hpp"
#include "sfgmp/io/csv.hpp"
#include "sfgmp/io/text.hpp"
#include "sfgmp/memory_budget.hpp"

#include <algorithm>
#include <cctype>
#include <climits>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <istream>
#include <limits>
#include <ostream>
#include <stdexcept>
#include <string_view>
#include <vector>

namespace sfgmp::io {
namespace {

constexpr char kMagic[8] = {'S', 'F', 'G', 'M', 'P', 'H', 'D', 'S'};
constexpr std::uint32_t kVersion = 1;
constexpr std::size_t kHeaderBytes = 24;
constexpr std::size_t kChecksumBytes = 8;
// Memory of one point of LabelledPoints<D>: D coordinates, a label and a scan id.
template <int D>
constexpr double kPointBytes = 8.0 * D + 2 * sizeof(int);

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

bool endsWithCsv(const std::string& path) {
  return path.size() >= 4 && lower(std::string_view(path).substr(path.size() - 4)) == ".csv";
}

// ---------------------------------------------------------------------------------------------
// CSV

struct CsvHeader {
  int dimension = 0;
  int x = -1, y = -1, z = -1, label = -1, scan = -1;
  std::size_t columns = 0;
};

bool skippable(std::string_view line) {
  const std::string_view t = trim(line);
  return t.empty() || t.front() == '#';
}

CsvHeader parseHeader(std::string_view line, const std::string& name, long lineNo) {
  std::vector<std::string> fields;
  const std::string where = name + ":" + std::to_string(lineNo) + ": ";
  if (!splitCsv(line, fields)) throw std::runtime_error(where + "unterminated quote in the header");
  CsvHeader h;
  h.columns = fields.size();
  for (std::size_t i = 0; i < fields.size(); ++i) {
    const std::string key = lower(trim(fields[i]));
    int* slot = key == "x"       ? &h.x
                : key == "y"     ? &h.y
                : key == "z"     ? &h.z
                : key == "label" ? &h.label
                : key == "scan"  ? &h.scan
                                 : nullptr;
    if (slot == nullptr) continue;
    if (*slot >= 0)
      throw std::runtime_error(where + "column '" + key + "' appears twice in the header");
    *slot = static_cast<int>(i);
  }
  std::string missing;
  if (h.x < 0) missing += " x";
  if (h.y < 0) missing += " y";
  if (h.label < 0) missing += " label";
  if (!missing.empty())
    throw std::runtime_error(where +
                             "the CSV header must name the columns x, y[, z] and label; "
                             "missing:" +
                             missing + " (header: " + quoteToken(line) + ")");
  h.dimension = h.z >= 0 ? 3 : 2;
  return h;
}

// Reads the header of a CSV stream; returns it and the line number it was on.
CsvHeader readHeader(std::istream& in, const std::string& name, long& lineNo) {
  std::string line;
  while (std::getline(in, line)) {
    ++lineNo;
    if (lineNo == 1 && line.size() >= 3 && line.compare(0, 3, "\xEF\xBB\xBF") == 0)
      line.erase(0, 3);  // UTF-8 byte-order mark
    if (skippable(line)) continue;
    return parseHeader(line, name, lineNo);
  }
  throw std::runtime_error(name + ": empty CSV file (no header line x,y[,z],label)");
}

// ---------------------------------------------------------------------------------------------
// native

template <int D>
std::string encodeNative(const LabelledPoints<D>& data) {
  const auto n = static_cast<std::size_t>(data.size());
  ByteWriter w;
  w.reserve(kHeaderBytes + n * (8 * D + 5) + kChecksumBytes);
  w.raw(kMagic, sizeof kMagic);
  w.u32(kVersion);
  w.u32(static_cast<std::uint32_t>(D));
  w.u64(n);
  for (std::size_t i = 0; i < n; ++i)
    for (int d = 0; d < D; ++d) w.f64(data.points(static_cast<Eigen::Index>(i), d));
  for (std::size_t i = 0; i < n; ++i)
    w.i8(static_cast<std::int8_t>(data.labels[static_cast<Eigen::Index>(i)]));
  for (std::size_t i = 0; i < n; ++i) w.i32(data.scan[static_cast<Eigen::Index>(i)]);
  const std::uint64_t sum = fnv1a64(w.bytes().data(), w.bytes().size());
  w.u64(sum);
  return std::move(w.bytes());
}

struct NativeHeader {
  std::uint32_t version = 0;
  std::uint32_t dimension = 0;
  std::uint64_t count = 0;
};

NativeHeader readNativeHeader(ByteReader& r) {
  char magic[8];
  if (r.remaining() < sizeof magic)
    r.fail("too short to be an sfgmp dataset (" + std::to_string(r.remaining()) + " bytes)");
  r.raw(magic, sizeof magic, "magic");
  if (std::memcmp(magic, kMagic, sizeof magic) != 0)
    r.fail("not an sfgmp dataset file (bad magic)");
  NativeHeader h;
  h.version = r.u32("version");
  if (h.version == 0 || h.version > kVersion)
    r.fail("dataset format version " + std::to_string(h.version) +
           " is not supported (this build reads version " + std::to_string(kVersion) + ")");
  h.dimension = r.u32("dimension");
  if (h.dimension != 2 && h.dimension != 3)
    r.fail("dimension " + std::to_string(h.dimension) + " is not 2 or 3 (corrupt file?)");
  h.count = r.u64("point count");
  return h;
}

template <int D>
LabelledPoints<D> decodeNative(std::string_view bytes, const std::string& path) {
  ByteReader r(bytes, path);
  const NativeHeader h = readNativeHeader(r);
  if (static_cast<int>(h.dimension) != D)
    r.fail("dataset has dimension " + std::to_string(h.dimension) + ", expected " +
           std::to_string(D));
  const std::uint64_t record = 8 * D + 5;
  const std::uint64_t payload = bytes.size() >= kHeaderBytes + kChecksumBytes
                                    ? bytes.size() - kHeaderBytes - kChecksumBytes
                                    : 0;
  if (bytes.size() < kHeaderBytes + kChecksumBytes || h.count > payload / record ||
      h.count * record != payload)
    r.fail("file size " + std::to_string(bytes.size()) + " bytes does not match its header (" +
           std::to_string(h.count) + " points of dimension " + std::to_string(D) + " need " +
           (h.count <= (std::uint64_t(1) << 58) / record
                ? std::to_string(kHeaderBytes + h.count * record + kChecksumBytes)
                : std::string("more")) +
           " bytes): truncated or corrupt file");
  const std::uint64_t stored = [&] {
    ByteReader tail(bytes.substr(bytes.size() - kChecksumBytes), path);
    return tail.u64("checksum");
  }();
  const std::uint64_t actual = fnv1a64(bytes.data(), bytes.size() - kChecksumBytes);
  if (stored != actual) r.fail("checksum mismatch: the file is corrupt");
  if (h.count > static_cast<std::uint64_t>(std::numeric_limits<Eigen::Index>::max()))
    r.fail("too many points");

  checkMemory(static_cast<double>(h.count), kPointBytes<D>,
              path + ": " + std::to_string(h.count) + " points");
  const auto n = static_cast<Eigen::Index>(h.count);
  LabelledPoints<D> data;
  data.points.resize(n, D);
  data.labels.resize(n);
  data.scan.resize(n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (int d = 0; d < D; ++d) {
      const double v = r.f64("coordinate");
      if (!std::isfinite(v)) r.fail("point " + std::to_string(i) + " has a non-finite coordinate");
      data.points(i, d) = v;
    }
  for (Eigen::Index i = 0; i < n; ++i) {
    const int label = r.i8("label");
    if (label != 0 && label != 1)
      r.fail("point " + std::to_string(i) + " has label " + std::to_string(label) +
             " (must be 0 or 1)");
    data.labels[i] = label;
  }
  for (Eigen::Index i = 0; i < n; ++i) data.scan[i] = r.i32("scan id");
  return data;
}

}  // namespace

// ---------------------------------------------------------------------------------------------

DatasetFormat detectDatasetFormat(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec) || !in)
    throw std::runtime_error(
        "cannot open dataset '" + path + "': " +
        (std::filesystem::exists(path, ec) ? "not a readable regular file" : "no such file"));
  char head[4096];
  in.read(head, sizeof head);
  const auto got = static_cast<std::size_t>(in.gcount());
  const std::size_t prefix = std::min(got, sizeof kMagic);
  if (prefix > 0 && std::memcmp(head, kMagic, prefix) == 0 &&
      (got >= sizeof kMagic || !endsWithCsv(path)))
    return DatasetFormat::Native;
  if (endsWithCsv(path)) return DatasetFormat::Csv;
  const bool text = std::none_of(head, head + got, [](char c) { return c == '\0'; });
  if (text && got > 0) return DatasetFormat::Csv;
  throw std::runtime_error("'" + path + "' is neither an sfgmp dataset (.hds) nor a CSV file");
}

int datasetDimension(const std::string& path) {
  if (detectDatasetFormat(path) == DatasetFormat::Native) {
    std::ifstream in(path, std::ios::binary);
    char head[kHeaderBytes];
    in.read(head, sizeof head);
    ByteReader r(std::string_view(head, static_cast<std::size_t>(in.gcount())), path);
    return static_cast<int>(readNativeHeader(r).dimension);
  }
  std::ifstream in(path, std::ios::binary);
  long lineNo = 0;
  return readHeader(in, path, lineNo).dimension;
}

template <int D>
void saveDatasetNative(const LabelledPoints<D>& data, const std::string& path) {
  data.validate(path.c_str());
  const std::string bytes = encodeNative(data);
  writeFileAtomic(path, bytes.data(), bytes.size());
}

template <int D>
LabelledPoints<D> loadDatasetNative(const std::string& path) {
  const std::string bytes = readFile(path);
  return decodeNative<D>(bytes, path);
}

template <int D>
void writeDatasetCsv(const LabelledPoints<D>& data, std::ostream& out) {
  out << (D == 3 ? "x,y,z,label,scan\n" : "x,y,label,scan\n");
  std::string line;
  for (Eigen::Index i = 0; i < data.size(); ++i) {
    line.clear();
    for (int d = 0; d < D; ++d) {
      appendShortest(line, data.points(i, d));
      line += ',';
    }
    line += std::to_string(data.labels[i]);
    line += ',';
    line += std::to_string(data.scan[i]);
    line += '\n';
    out << line;
  }
}

template <int D>
void saveDatasetCsv(const LabelledPoints<D>& data, const std::string& path) {
  data.validate(path.c_str());
  writeFileAtomic(path, [&](std::ostream& out) { writeDatasetCsv(data, out); });
}

template <int D>
LabelledPoints<D> readDatasetCsv(std::istream& in, const std::string& name) {
  long lineNo = 0;
  const CsvHeader h = readHeader(in, name, lineNo);
  if (h.dimension != D)
    throw std::runtime_error(name + ": CSV has " + std::to_string(h.dimension) +
                             "D points (columns x, y" + (h.dimension == 3 ? ", z" : "") +
                             "), expected " + std::to_string(D) + "D");
  const int axis[3] = {h.x, h.y, h.z};
  std::vector<double> coords;
  std::vector<int> labels, scans;
  std::vector<std::string> fields;
  std::string line;
  while (std::getline(in, line)) {
    ++lineNo;
    if (skippable(line)) continue;
    auto where = [&] { return name + ":" + std::to_string(lineNo) + ": "; };
    if (labels.size() == labels.capacity())  // the vectors double, then the dataset is built
      checkMemory(3.0 * static_cast<double>(labels.size() + 1), kPointBytes<D>,
                  where() + "the CSV rows read so far");
    if (!splitCsv(line, fields)) throw std::runtime_error(where() + "unterminated quote");
    if (fields.size() != h.columns)
      throw std::runtime_error(where() + "expected " + std::to_string(h.columns) +
                               " fields (as in the header), found " +
                               std::to_string(fields.size()));
    for (int d = 0; d < D; ++d) {
      double v;
      if (!parseFinite(fields[static_cast<std::size_t>(axis[d])], v))
        throw std::runtime_error(where() + "column " + "xyz"[d] + " is not a finite number: " +
                                 quoteToken(fields[static_cast<std::size_t>(axis[d])]));
      coords.push_back(v);
    }
    double label;
    const std::string& labelText = fields[static_cast<std::size_t>(h.label)];
    if (!parseFinite(labelText, label) || !(label == 1 || label == 0 || label == -1))
      throw std::runtime_error(where() + "label must be 1 (occupied), 0 or -1 (free), got " +
                               quoteToken(labelText));
    labels.push_back(label == 1 ? 1 : 0);
    int scan = -1;
    if (h.scan >= 0) {
      const std::string& scanText = fields[static_cast<std::size_t>(h.scan)];
      long long s;
      double sd;
      if (parseInteger(scanText, s)) {
      } else if (parseFinite(scanText, sd) && sd == std::floor(sd) && std::abs(sd) < 1e15) {
        s = static_cast<long long>(sd);
      } else {
        throw std::runtime_error(where() + "scan must be an integer, got " +
                                 quoteToken(scanText));
      }
      if (s < INT_MIN || s > INT_MAX)
        throw std::runtime_error(where() + "scan id " + scanText + " is out of range");
      scan = static_cast<int>(s);
    }
    scans.push_back(scan);
  }
  if (in.bad())
    throw std::runtime_error(name + ": read error after line " + std::to_string(lineNo));
  LabelledPoints<D> data;
  const auto n = static_cast<Eigen::Index>(labels.size());
  data.points.resize(n, D);
  data.labels.resize(n);
  data.scan.resize(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (int d = 0; d < D; ++d) data.points(i, d) = coords[static_cast<std::size_t>(i * D + d)];
    data.labels[i] = labels[static_cast<std::size_t>(i)];
    data.scan[i] = scans[static_cast<std::size_t>(i)];
  }
  return data;
}

template <int D>
LabelledPoints<D> loadDatasetCsv(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw std::runtime_error(
        "cannot open dataset '" + path +
        "': " + (std::filesystem::exists(path, ec) ? "not a regular file" : "no such file"));
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot open dataset '" + path + "'");
  return readDatasetCsv<D>(in, path);
}

template <int D>
LabelledPoints<D> loadDataset(const std::string& path) {
  return detectDatasetFormat(path) == DatasetFormat::Native ? loadDatasetNative<D>(path)
                                                            : loadDatasetCsv<D>(path);
}

template <int D>
void saveDataset(const LabelledPoints<D>& data, const std::string& path) {
  if (endsWithCsv(path))
    saveDatasetCsv(data, path);
  else
    saveDatasetNative(data, path);
}

#define SFGMP_INSTANTIATE(D)                                                        \
  template LabelledPoints<D> loadDataset<D>(const std::string&);                    \
  template void saveDataset<D>(const LabelledPoints<D>&, const std::string&);       \
  template void saveDatasetNative<D>(const LabelledPoints<D>&, const std::string&); \
  template LabelledPoints<D> loadDatasetNative<D>(const std::string&);              \
  template void saveDatasetCsv<D>(const LabelledPoints<D>&, const std::string&);    \
  template LabelledPoints<D> loadDatasetCsv<D>(const std::string&);                 \
  template LabelledPoints<D> readDatasetCsv<D>(std::istream&, const std::string&);  \
  template void writeDatasetCsv<D>(const LabelledPoints<D>&, std::ostream&);
SFGMP_INSTANTIATE(2)
SFGMP_INSTANTIATE(3)
#undef SFGMP_INSTANTIATE

}  // namespace sfgmp::io
