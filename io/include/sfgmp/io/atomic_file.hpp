#pragma once
/// \file atomic_file.hpp
/// \brief Whole-file writes that never leave a half-written file behind, and whole-file reads.
///
/// A write goes to a hidden temporary file in the destination's folder
/// (`.<name>.tmp.<pid>.<n>`), is flushed to disk (fsync), and is renamed over the destination,
/// which is atomic on POSIX file systems: a reader sees either the old file or the complete new
/// one. On any failure the temporary file is removed and std::runtime_error names the path.
/// The new file gets the usual permissions (0666 minus the umask). A symbolic link at the
/// destination is replaced by the file, not followed.

#include <cstddef>
#include <functional>
#include <iosfwd>
#include <string>
#include <string_view>

namespace sfgmp::io {

/// \brief A file being written atomically: write(), then commit(); destroyed uncommitted, the
/// temporary file is removed and the destination is left untouched.
class AtomicFileWriter {
 public:
  /// \brief Creates the temporary file beside `path`; throws std::runtime_error naming the path.
  explicit AtomicFileWriter(std::string path);
  ~AtomicFileWriter();
  AtomicFileWriter(const AtomicFileWriter&) = delete;
  AtomicFileWriter& operator=(const AtomicFileWriter&) = delete;

  /// \brief Appends `size` bytes (buffered); throws std::runtime_error naming the path.
  void write(const void* data, std::size_t size);
  /// \brief Appends the bytes of `data`.
  void write(std::string_view data) { write(data.data(), data.size()); }
  /// \brief Flushes, fsyncs and renames the temporary file over the destination.
  void commit();
  /// \brief Removes the temporary file without touching the destination (idempotent).
  void abort() noexcept;

  /// \brief The destination path.
  const std::string& path() const { return path_; }

 private:
  void flushBuffer();
  void writeAll(const char* data, std::size_t size);

  std::string path_;
  std::string tempPath_;
  int fd_ = -1;
  int slot_ = -1;  // entry in the registry of temporary files (removeTemporaryFiles)
  bool committed_ = false;
  std::string buffer_;
};

/// \brief Groups the writes of one command so that its outputs appear together or not at all.
///
/// While a group is open (one per process), AtomicFileWriter::commit() completes the temporary
/// file but defers its rename; commit() renames every file of the group with SIGINT and SIGTERM
/// blocked, so a signal lands before the first rename or after the last. A group destroyed
/// uncommitted (an exception, an error exit) removes its temporary files: no output is changed.
class OutputGroup {
 public:
  /// \brief Opens the group; throws std::logic_error when one is open already.
  OutputGroup();
  ~OutputGroup();
  OutputGroup(const OutputGroup&) = delete;
  OutputGroup& operator=(const OutputGroup&) = delete;
  /// \brief Renames every completed file over its destination (in the order written).
  void commit();
};

/// \brief Removes every temporary file a writer or an open OutputGroup holds. Async-signal-safe:
/// for a SIGINT / SIGTERM handler that then ends the process (the CLI's).
void removeTemporaryFiles() noexcept;

/// \brief Writes `size` bytes to `path` atomically (see the file comment).
void writeFileAtomic(const std::string& path, const void* data, std::size_t size);

/// \brief Writes `data` to `path` atomically.
void writeFileAtomic(const std::string& path, std::string_view data);

/// \brief Writes what `produce` puts on the stream to `path` atomically; an exception thrown by
/// `produce` (or a failed stream) leaves the destination untouched and is propagated.
void writeFileAtomic(const std::string& path, const std::function<void(std::ostream&)>& produce);

/// \brief Reads the whole regular file `path` into memory. Throws std::runtime_error naming the
/// path when it is missing, not a regular file, unreadable, or larger than `maxBytes`.
std::string readFile(const std::string& path, std::size_t maxBytes = std::size_t(1) << 34);

}  // namespace sfgmp::io
