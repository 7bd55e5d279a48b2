/// \file rawlog.cpp
/// \brief Reading scans from MRPT rawlogs (both formats) and simple maps, and writing scans as
/// either.

#include "sfgmp/mrpt/rawlog.hpp"

#include "sfgmp/io/atomic_file.hpp"
#include "sfgmp/memory_budget.hpp"

#include <mrpt/io/CMemoryStream.h>
#include <mrpt/maps/CSimpleMap.h>
#include <mrpt/io/zip.h>
#include <mrpt/obs/CActionCollection.h>
#include <mrpt/obs/CActionRobotMovement2D.h>
#include <mrpt/obs/CActionRobotMovement3D.h>
#include <mrpt/obs/CObservationComment.h>
#include <mrpt/obs/CObservationOdometry.h>
#include <mrpt/obs/CObservationRobotPose.h>
#include <mrpt/obs/CRawlog.h>
#include <mrpt/obs/CSensoryFrame.h>
#include <mrpt/poses/CPose3DPDFGaussian.h>
#include <mrpt/serialization/CArchive.h>

#include <zlib.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <system_error>

namespace sfgmp::mrpt {
namespace {

namespace obs = ::mrpt::obs;

// The gist of an exception message: MRPT's carry "==== MRPT exception ====" banners, one
// "Message: ..." line per nesting level and call-stack dumps; keep the messages only.
std::string gist(const std::exception& e) {
  const std::string s = e.what();
  std::string messages, firstOther;
  size_t start = 0;
  while (start <= s.size()) {
    const size_t end = std::min(s.find('\n', start), s.size());
    std::string line = s.substr(start, end - start);
    const size_t b = line.find_first_not_of(" \t");
    line = b == std::string::npos ? "" : line.substr(b);
    if (line.rfind("Message:", 0) == 0) {
      const size_t m = line.find_first_not_of(" \t", 8);
      if (m != std::string::npos) messages += (messages.empty() ? "" : " / ") + line.substr(m);
    } else if (firstOther.empty() && !line.empty() && line.rfind("====", 0) != 0) {
      firstOther = line;
    }
    start = end + 1;
  }
  std::string g = !messages.empty() ? messages : (!firstOther.empty() ? firstOther : s);
  // We already decompress: MRPT's hint about gz streams would mislead.
  const std::string hint = " (Perhaps it's a gz-compressed stream? Use a GZ-stream for reading)";
  for (size_t p = g.find(hint); p != std::string::npos; p = g.find(hint)) g.erase(p, hint.size());
  return g;
}

// The file's bytes, gunzipped when compressed (zlib reads a plain file as it is). Read in
// chunks so that the decompressed size is checked against the memory budget as it grows: a
// small corrupt or hostile .gz can expand without bound.
std::vector<uint8_t> readDecompressed(const std::string& path, const std::string& name) {
  gzFile in = gzopen(path.c_str(), "rb");
  if (in == nullptr) throw std::runtime_error(name + ": cannot be opened");
  std::vector<uint8_t> bytes;
  constexpr std::size_t kChunk = 1 << 20;
  try {
    while (true) {
      if (bytes.size() + kChunk > bytes.capacity())  // growing: the vector may double
        checkMemory(2.0 * static_cast<double>(bytes.size() + kChunk), 1,
                    name + ": decompressed bytes");
      const std::size_t done = bytes.size();
      bytes.resize(done + kChunk);
      const int n = gzread(in, bytes.data() + done, static_cast<unsigned>(kChunk));
      if (n < 0) {
        int code = 0;
        const std::string why = gzerror(in, &code);
        throw std::runtime_error(name + ": cannot be decompressed: " + why);
      }
      bytes.resize(done + static_cast<std::size_t>(n));
      if (n == 0) break;
    }
  } catch (...) {
    gzclose(in);
    throw;
  }
  gzclose(in);
  return bytes;
}

// The decompressed bytes of a gzip (or plain) MRPT file; `kind` names the file in messages.
std::vector<uint8_t> decompressFile(const std::string& path, const char* kind) {
  const std::string name = std::string(kind) + " " + path;
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw std::runtime_error(name + ": no such file");
  if (!std::filesystem::is_regular_file(path, ec))
    throw std::runtime_error(name + ": not a regular file");
  return readDecompressed(path, name);
}

// MRPT scans for `scans`, with the robot pose of each. Everything is converted before anything
// is written: a scan MRPT cannot represent must not leave a partial file.
void convertScans(const std::vector<LaserScan>& scans, const RawlogWriteOptions& options,
                  std::vector<obs::CObservation2DRangeScan::Ptr>& observations,
                  std::vector<::mrpt::poses::CPose2D>& poses, const char* caller) {
  if (options.compression < 0 || options.compression > 9)
    throw InvalidArgument(std::string(caller) + ": compression must be 0..9, got " +
                          std::to_string(options.compression));
  observations.clear();
  observations.reserve(scans.size());
  poses.assign(scans.size(), ::mrpt::poses::CPose2D());
  for (size_t i = 0; i < scans.size(); ++i) {
    auto o = obs::CObservation2DRangeScan::Create();
    const std::string what = std::string(caller) + ": scan " + std::to_string(i);
    toMrptScan(scans[i], *o, poses[i], options.angleTolerance, what.c_str());
    o->sensorLabel = options.sensorLabel;
    observations.push_back(std::move(o));
  }
}

// gzip-compresses what `memory` holds and writes it atomically (temporary file, fsync, rename).
void writeCompressed(const ::mrpt::io::CMemoryStream& memory, const std::string& path,
                     int compression, const char* kind) {
  const auto* begin = static_cast<const uint8_t*>(memory.getRawBufferData());
  const std::vector<uint8_t> raw(begin, begin + memory.getTotalBytesCount());
  std::vector<uint8_t> gz;
  if (!::mrpt::io::zip::compress_gz_data_block(raw, gz, compression))
    throw std::runtime_error(std::string(kind) + " " + path + ": gzip compression failed");
  sfgmp::io::AtomicFileWriter file(path);
  file.write(gz.data(), gz.size());
  file.commit();
}

// Reads the objects of an MRPT archive in `bytes` one by one, calling `handle` for each;
// messages name `kind path`, the entry and its offset.
template <class Handle>
void readObjects(const std::vector<uint8_t>& bytes, const std::string& name, Handle&& handle) {
  ::mrpt::io::CMemoryStream memory;
  memory.assignMemoryNotOwn(bytes.data(), bytes.size());
  auto archive = ::mrpt::serialization::archiveFrom(memory);
  size_t index = 0;
  while (memory.getPosition() < memory.getTotalBytesCount()) {
    const uint64_t offset = memory.getPosition();
    const auto where = [&] {
      return name + ": entry " + std::to_string(index) + " at byte " + std::to_string(offset) +
             " (of " + std::to_string(bytes.size()) + " uncompressed)";
    };
    ::mrpt::serialization::CSerializable::Ptr object;
    try {
      object = archive.ReadObject();
    } catch (const std::bad_alloc&) {
      throw std::runtime_error(where() + " is corrupt (implausible sizes)");
    } catch (const std::exception& e) {
      // MRPT wraps the end-of-stream error of a cut entry in other exceptions: a read that
      // stopped at the very end of the data is a truncated file.
      if (memory.getPosition() >= memory.getTotalBytesCount())
        throw std::runtime_error(where() + " is truncated (the file ends inside it): " + gist(e));
      throw std::runtime_error(where() + " is corrupt or not an MRPT object: " + gist(e));
    }
    if (!object) throw std::runtime_error(where() + " is an empty (null) object");
    try {
      handle(*object);
    } catch (const std::exception& e) {
      throw std::runtime_error(where() + ": " + gist(e));
    }
    ++index;
  }
}

enum class Format { Unknown, ActionsObservations, ObservationsOnly };

class RawlogScanReader {
 public:
  RawlogScanReader(const RawlogImportOptions& options, std::vector<LaserScan>& out)
      : options_(options),
        out_(out),
        pose_(options.initialX, options.initialY, options.initialPhi) {}

  // Handles one top-level rawlog entry; throws std::runtime_error (message without the file).
  void entry(const ::mrpt::serialization::CSerializable& object) {
    if (const auto* whole = dynamic_cast<const obs::CRawlog*>(&object)) {
      // A CRawlog object serialised as a whole: its entries, in order.
      for (const auto& e : *whole)
        if (e) entry(*e);
      return;
    }
    if (dynamic_cast<const obs::CObservationComment*>(&object) != nullptr) return;
    if (const auto* acts = dynamic_cast<const obs::CActionCollection*>(&object)) {
      decide(Format::ActionsObservations);
      if (format_ == Format::ActionsObservations) applyActions(*acts);
      return;
    }
    if (const auto* frame = dynamic_cast<const obs::CSensoryFrame*>(&object)) {
      decide(Format::ActionsObservations);
      for (const auto& o : *frame)
        if (o) observation(*o);
      return;
    }
    if (const auto* o = dynamic_cast<const obs::CObservation*>(&object)) {
      decide(Format::ObservationsOnly);
      observation(*o);
      return;
    }
    throw std::runtime_error(std::string("not a rawlog entry (an object of class ") +
                             object.GetRuntimeClass()->className + ")");
  }

 private:
  void decide(Format f) {
    if (format_ == Format::Unknown) format_ = f;
  }

  void applyActions(const obs::CActionCollection& acts) {
    ::mrpt::poses::CPose2D increment;
    if (auto mv = acts.getBestMovementEstimation()) {
      increment = mv->poseChange ? mv->poseChange->getMeanVal() : mv->rawOdometryIncrementReading;
    } else if (auto mv3 = acts.getActionByClass<obs::CActionRobotMovement3D>()) {
      increment = ::mrpt::poses::CPose2D(mv3->poseChange.mean);
    } else {
      return;  // no motion in this collection
    }
    pose_ = pose_ + increment;
    havePose_ = true;
  }

  void observation(const obs::CObservation& o) {
    if (const auto* scan = dynamic_cast<const obs::CObservation2DRangeScan*>(&o)) {
      if (!options_.sensorLabel.empty() && scan->sensorLabel != options_.sensorLabel) return;
      if (format_ == Format::ObservationsOnly && options_.requirePose && !havePose_) return;
      LaserScan s;
      if (fromMrptScan(*scan, ::mrpt::poses::CPose3D(pose_), s, options_.scan))
        out_.push_back(std::move(s));
      return;
    }
    if (format_ != Format::ObservationsOnly) return;  // actions carry the motion
    if (const auto* odo = dynamic_cast<const obs::CObservationOdometry*>(&o)) {
      if (options_.poseSource == PoseSource::RobotPose) return;
      pose_ = odo->odometry;
      havePose_ = true;
    } else if (const auto* rp = dynamic_cast<const obs::CObservationRobotPose*>(&o)) {
      if (options_.poseSource == PoseSource::Odometry) return;
      pose_ = ::mrpt::poses::CPose2D(rp->pose.mean);
      havePose_ = true;
    }
  }

  const RawlogImportOptions& options_;
  std::vector<LaserScan>& out_;
  Format format_ = Format::Unknown;
  ::mrpt::poses::CPose2D pose_;
  bool havePose_ = false;
};

}  // namespace

std::vector<LaserScan> readRawlogScans(const std::string& path,
                                       const RawlogImportOptions& options) {
  options.validate();
  const std::vector<uint8_t> bytes = decompressFile(path, "rawlog");
  std::vector<LaserScan> scans;
  RawlogScanReader reader(options, scans);
  readObjects(bytes, "rawlog " + path,
              [&](const ::mrpt::serialization::CSerializable& object) { reader.entry(object); });
  return scans;
}

std::string toString(RawlogFormat format) {
  return format == RawlogFormat::ActionsSensoryFrames ? "actions" : "observations";
}

RawlogFormat rawlogFormatFromString(const std::string& name) {
  if (name == "observations") return RawlogFormat::ObservationsOnly;
  if (name == "actions") return RawlogFormat::ActionsSensoryFrames;
  throw InvalidArgument("rawlog format '" + name + "': expected observations or actions");
}

void writeRawlogScans(const std::vector<LaserScan>& scans, const std::string& path,
                      const RawlogWriteOptions& options) {
  std::vector<obs::CObservation2DRangeScan::Ptr> observations;
  std::vector<::mrpt::poses::CPose2D> poses;
  convertScans(scans, options, observations, poses, "writeRawlogScans");
  ::mrpt::io::CMemoryStream memory;
  {
    auto archive = ::mrpt::serialization::archiveFrom(memory);
    ::mrpt::poses::CPose2D previous;  // the first increment starts at the origin
    for (size_t i = 0; i < scans.size(); ++i) {
      const auto stamp = observations[i]->timestamp;
      if (options.format == RawlogFormat::ObservationsOnly) {
        obs::CObservationOdometry odometry;
        odometry.odometry = poses[i];
        odometry.timestamp = stamp;
        odometry.sensorLabel = "ODOMETRY";
        archive << odometry;
        archive << *observations[i];
      } else {
        obs::CActionRobotMovement2D motion;
        motion.computeFromOdometry(poses[i] - previous, options.motionModel);
        motion.timestamp = stamp;
        obs::CActionCollection actions;
        actions.insert(motion);
        obs::CSensoryFrame frame;
        frame.insert(observations[i]);
        archive << actions << frame;
        previous = poses[i];
      }
    }
  }
  writeCompressed(memory, path, options.compression, "rawlog");
}

void writeSimplemap(const std::vector<LaserScan>& scans, const std::string& path,
                    const RawlogWriteOptions& options) {
  std::vector<obs::CObservation2DRangeScan::Ptr> observations;
  std::vector<::mrpt::poses::CPose2D> poses;
  convertScans(scans, options, observations, poses, "writeSimplemap");
  ::mrpt::maps::CSimpleMap map;
  for (size_t i = 0; i < scans.size(); ++i) {
    auto pose = ::mrpt::poses::CPose3DPDFGaussian::Create();
    pose->mean = ::mrpt::poses::CPose3D(poses[i]);
    pose->cov.setZero();
    auto frame = obs::CSensoryFrame::Create();
    frame->insert(observations[i]);
    map.insert(pose, frame);
  }
  ::mrpt::io::CMemoryStream memory;
  {
    auto archive = ::mrpt::serialization::archiveFrom(memory);
    archive << map;
  }
  writeCompressed(memory, path, options.compression, "simplemap");
}

std::vector<LaserScan> readSimplemapScans(const std::string& path,
                                          const ScanImportOptions& options) {
  options.validate();
  const std::string name = "simplemap " + path;
  const std::vector<uint8_t> bytes = decompressFile(path, "simplemap");
  std::vector<LaserScan> scans;
  readObjects(bytes, name, [&](const ::mrpt::serialization::CSerializable& object) {
    const auto* map = dynamic_cast<const ::mrpt::maps::CSimpleMap*>(&object);
    if (map == nullptr)
      throw std::runtime_error(std::string("not a simple map (an object of class ") +
                               object.GetRuntimeClass()->className + ")");
    for (size_t k = 0; k < map->size(); ++k) {
      const auto [pose, frame] = map->get(k);
      if (!pose) throw std::runtime_error("keyframe " + std::to_string(k) + " has no pose");
      if (!frame) continue;
      const ::mrpt::poses::CPose3D mean = pose->getMeanVal();
      for (const auto& o : *frame) {
        const auto* scan = dynamic_cast<const obs::CObservation2DRangeScan*>(o.get());
        if (scan == nullptr) continue;
        LaserScan s;
        if (fromMrptScan(*scan, mean, s, options)) scans.push_back(std::move(s));
      }
    }
  });
  return scans;
}

}  // namespace sfgmp::mrpt
