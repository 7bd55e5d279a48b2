/// \file atomic_file.cpp
/// \brief Atomic whole-file writes (temporary file + fsync + rename) and whole-file reads.

#include "sfgmp/io/atomic_file.hpp"

#include "sfgmp/memory_budget.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <memory>
#include <filesystem>
#include <mutex>
#include <sstream>
#include <utility>
#include <vector>
#include <stdexcept>

namespace sfgmp::io {
namespace {

namespace fs = std::filesystem;

std::string errnoText() { return std::strerror(errno); }

[[noreturn]] void fail(const std::string& path, const std::string& what) {
  throw std::runtime_error("cannot write '" + path + "': " + what);
}

// Fsyncs the folder so that the rename itself survives a crash (best effort: some file systems
// refuse to open or sync folders).
void syncFolder(const fs::path& folder) {
  const int dfd = ::open(folder.empty() ? "." : folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd < 0) return;
  (void)::fsync(dfd);
  ::close(dfd);
}

constexpr std::size_t kBufferSize = std::size_t(1) << 20;

// The temporary files that exist, for removeTemporaryFiles() in a signal handler: fixed slots
// (no allocation). A slot is claimed (free -> writing), its path copied, then published
// (ready) before the file is created; it is freed after the file is renamed or removed. The
// handler only reads ready slots.
constexpr int kTempSlots = 256;
constexpr std::size_t kTempPathMax = 4096;
enum SlotState : int { kFree = 0, kWriting = 1, kReady = 2 };
struct TempSlot {
  std::atomic<int> state{kFree};
  char path[kTempPathMax];
};
TempSlot tempSlots[kTempSlots];

int claimTempSlot(const std::string& path) {
  if (path.size() >= kTempPathMax) return -1;
  for (int i = 0; i < kTempSlots; ++i) {
    int expected = kFree;
    if (!tempSlots[i].state.compare_exchange_strong(expected, kWriting, std::memory_order_acquire))
      continue;
    std::memcpy(tempSlots[i].path, path.c_str(), path.size() + 1);
    tempSlots[i].state.store(kReady, std::memory_order_release);
    return i;
  }
  return -1;  // more than kTempSlots files open at once: not removed by a signal handler
}

void releaseTempSlot(int slot) {
  if (slot >= 0) tempSlots[slot].state.store(kFree, std::memory_order_release);
}

// The open OutputGroup's deferred renames (temporary file, destination, slot).
struct Deferred {
  std::string temp, target;
  int slot;
};
std::mutex groupMutex;
std::vector<Deferred>* openGroup = nullptr;

}  // namespace

void removeTemporaryFiles() noexcept {
  for (auto& slot : tempSlots)
    if (slot.state.load(std::memory_order_acquire) == kReady) ::unlink(slot.path);
}

OutputGroup::OutputGroup() {
  const std::lock_guard<std::mutex> lock(groupMutex);
  if (openGroup != nullptr) throw std::logic_error("an OutputGroup is open already");
  openGroup = new std::vector<Deferred>();
}

OutputGroup::~OutputGroup() {
  std::vector<Deferred>* files = nullptr;
  {
    const std::lock_guard<std::mutex> lock(groupMutex);
    std::swap(files, openGroup);
  }
  if (files == nullptr) return;
  for (const Deferred& d : *files) {
    ::unlink(d.temp.c_str());
    releaseTempSlot(d.slot);
  }
  delete files;
}

void OutputGroup::commit() {
  std::vector<Deferred>* files = nullptr;
  {
    const std::lock_guard<std::mutex> lock(groupMutex);
    std::swap(files, openGroup);
  }
  if (files == nullptr) return;
  const std::unique_ptr<std::vector<Deferred>> owned(files);
  sigset_t block, previous;
  sigemptyset(&block);
  sigaddset(&block, SIGINT);
  sigaddset(&block, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &block, &previous);
  std::string error;
  for (const Deferred& d : *files) {
    if (error.empty() && ::rename(d.temp.c_str(), d.target.c_str()) != 0)
      error = "cannot write '" + d.target + "': rename failed: " + errnoText();
    if (!error.empty()) ::unlink(d.temp.c_str());
    releaseTempSlot(d.slot);
    if (error.empty()) syncFolder(fs::path(d.target).parent_path());
  }
  pthread_sigmask(SIG_SETMASK, &previous, nullptr);
  if (!error.empty()) throw std::runtime_error(error);
}

AtomicFileWriter::AtomicFileWriter(std::string path) : path_(std::move(path)) {
  if (path_.empty()) throw std::runtime_error("cannot write a file with an empty path");
  const fs::path target(path_);
  if (fs::is_directory(target)) fail(path_, "it is a directory");
  const fs::path folder = target.parent_path();
  if (!folder.empty() && !fs::is_directory(folder))
    fail(path_, "folder '" + folder.string() + "' does not exist");
  static std::atomic<unsigned> counter{0};
  for (int attempt = 0; attempt < 100; ++attempt) {
    const std::string name = "." + target.filename().string() + ".tmp." +
                             std::to_string(::getpid()) + "." + std::to_string(counter++);
    const fs::path temp = folder.empty() ? fs::path(name) : folder / name;
    slot_ = claimTempSlot(temp.string());  // before the file exists: a signal may come anytime
    fd_ = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd_ >= 0) {
      tempPath_ = temp.string();
      buffer_.reserve(kBufferSize);
      return;
    }
    const int error = errno;
    releaseTempSlot(slot_);
    slot_ = -1;
    if (error != EEXIST)
      fail(path_, "cannot create temporary file '" + temp.string() + "': " + std::strerror(error));
  }
  fail(path_, "cannot find a free temporary file name");
}

AtomicFileWriter::~AtomicFileWriter() { abort(); }

void AtomicFileWriter::writeAll(const char* data, std::size_t size) {
  while (size > 0) {
    const ssize_t n = ::write(fd_, data, size);
    if (n < 0) {
      if (errno == EINTR) continue;
      const std::string why = errnoText();
      abort();
      fail(path_, why);
    }
    data += n;
    size -= static_cast<std::size_t>(n);
  }
}

void AtomicFileWriter::flushBuffer() {
  writeAll(buffer_.data(), buffer_.size());
  buffer_.clear();
}

void AtomicFileWriter::write(const void* data, std::size_t size) {
  if (fd_ < 0) fail(path_, committed_ ? "already committed" : "writer was aborted");
  const char* bytes = static_cast<const char*>(data);
  if (buffer_.size() + size > kBufferSize) flushBuffer();
  if (size >= kBufferSize) {
    writeAll(bytes, size);  // large block: no copy
    return;
  }
  buffer_.append(bytes, size);
}

void AtomicFileWriter::commit() {
  if (fd_ < 0) fail(path_, committed_ ? "already committed" : "writer was aborted");
  flushBuffer();
  if (::fsync(fd_) != 0) {
    const std::string why = errnoText();
    abort();
    fail(path_, "fsync failed: " + why);
  }
  if (::close(fd_) != 0) {
    fd_ = -1;
    const std::string why = errnoText();
    abort();
    fail(path_, "close failed: " + why);
  }
  fd_ = -1;
  {
    const std::lock_guard<std::mutex> lock(groupMutex);
    if (openGroup != nullptr) {  // the group renames it
      openGroup->push_back({tempPath_, path_, slot_});
      committed_ = true;
      tempPath_.clear();
      slot_ = -1;
      return;
    }
  }
  if (::rename(tempPath_.c_str(), path_.c_str()) != 0) {
    const std::string why = errnoText();
    abort();
    fail(path_, "rename failed: " + why);
  }
  committed_ = true;
  tempPath_.clear();
  releaseTempSlot(slot_);
  slot_ = -1;
  syncFolder(fs::path(path_).parent_path());
}

void AtomicFileWriter::abort() noexcept {
  if (fd_ >= 0) {
    ::close(fd_);
    fd_ = -1;
  }
  if (!tempPath_.empty()) {
    ::unlink(tempPath_.c_str());
    tempPath_.clear();
  }
  releaseTempSlot(slot_);
  slot_ = -1;
}

void writeFileAtomic(const std::string& path, const void* data, std::size_t size) {
  AtomicFileWriter writer(path);
  writer.write(data, size);
  writer.commit();
}

void writeFileAtomic(const std::string& path, std::string_view data) {
  writeFileAtomic(path, data.data(), data.size());
}

void writeFileAtomic(const std::string& path, const std::function<void(std::ostream&)>& produce) {
  std::ostringstream out;
  produce(out);
  if (!out) fail(path, "formatting the contents failed");
  const std::string bytes = std::move(out).str();
  writeFileAtomic(path, bytes.data(), bytes.size());
}

std::string readFile(const std::string& path, std::size_t maxBytes) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw std::runtime_error("cannot open '" + path + "': " + errnoText());
  struct stat st{};
  if (::fstat(fd, &st) != 0) {
    const std::string why = errnoText();
    ::close(fd);
    throw std::runtime_error("cannot read '" + path + "': " + why);
  }
  if (!S_ISREG(st.st_mode)) {
    ::close(fd);
    throw std::runtime_error("cannot read '" + path + "': not a regular file");
  }
  const auto size = static_cast<std::size_t>(st.st_size);
  if (size > maxBytes) {
    ::close(fd);
    throw std::runtime_error("cannot read '" + path + "': " + std::to_string(size) +
                             " bytes is more than the limit of " + std::to_string(maxBytes));
  }
  try {
    checkMemory(static_cast<double>(size), 1, path + ": the file's bytes");
  } catch (...) {
    ::close(fd);
    throw;
  }
  std::string bytes(size, '\0');
  std::size_t done = 0;
  while (done < size) {
    const ssize_t n = ::read(fd, bytes.data() + done, size - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      const std::string why = errnoText();
      ::close(fd);
      throw std::runtime_error("cannot read '" + path + "': " + why);
    }
    if (n == 0) break;  // file shrank while reading
    done += static_cast<std::size_t>(n);
  }
  ::close(fd);
  bytes.resize(done);
  return bytes;
}

}  // namespace sfgmp::io
