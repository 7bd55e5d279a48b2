#pragma once
/// \file memory_budget.hpp
/// \brief One memory budget for the whole process: every size that comes from a file or an
/// option is checked against it before anything that large is allocated.
///
/// Readers (maps, datasets, logs, OctoMaps, MRPT archives) and feature builders call
/// checkMemory() with the element count they are about to allocate; when it would not fit, the
/// call throws ResourceLimit naming the input, the size and the budget, instead of letting the
/// allocator end in std::bad_alloc or the OOM killer. The faces set the budget: the CLI from
/// `--max-memory`, Python from `sfgmp.set_memory_budget`; without either, the environment
/// variable SFGMP_MAX_MEMORY (any process: CLI, Python, an MRPT application with the plugin),
/// else half of the machine's memory.

#include "sfgmp/types.hpp"

#include <cstdint>
#include <string>

namespace sfgmp {

/// \brief Thrown when an allocation would exceed the memory budget (an InvalidArgument, so every
/// face reports it like any other bad input: exit 1 in the CLI, ValueError in Python).
class ResourceLimit : public InvalidArgument {
 public:
  using InvalidArgument::InvalidArgument;
};

/// \brief Physical memory of the machine (bytes), 0 when unknown.
std::uint64_t physicalMemory();

/// \brief The default budget: SFGMP_MAX_MEMORY when set (parseByteSize; a malformed value throws
/// InvalidArgument naming the variable), else half of physicalMemory() (8 GiB when unknown).
std::uint64_t defaultMemoryBudget();

/// \brief The current process-wide budget (bytes).
std::uint64_t memoryBudget();

/// \brief Sets the budget (bytes); 0 restores defaultMemoryBudget(). Thread-safe.
void setMemoryBudget(std::uint64_t bytes);

/// \brief Parses a byte size: a number with an optional unit K, M, G, T (powers of 1024; "KiB",
/// "MB", ... and lower case accepted) or a percentage of physicalMemory() ("50%").
/// Throws InvalidArgument naming `what` and the text.
std::uint64_t parseByteSize(const std::string& text, const std::string& what = "size");

/// \brief A human-sized byte count: "512 B", "3.4 MiB", "1.4 GiB".
std::string formatBytes(double bytes);

/// \brief A human-sized count: "950", "1.44e+09" for large numbers.
std::string formatCount(double count);

/// \brief Throws ResourceLimit when count * elementBytes exceeds the budget (computed in floating
/// point, so absurd counts cannot overflow). `what` names the input and the quantity, e.g.
/// "geb079.bt: sparse features (spacing 0.01 m)"; the message reads
/// "<what>: 1.44e+09 x 8 B = 10.7 GiB would exceed the memory budget of 6 GiB (--max-memory, ...)".
void checkMemory(double count, double elementBytes, const std::string& what);

/// \brief Scoped budget for tests and for the faces: sets `bytes`, restores the previous one.
class ScopedMemoryBudget {
 public:
  explicit ScopedMemoryBudget(std::uint64_t bytes);
  ~ScopedMemoryBudget();
  ScopedMemoryBudget(const ScopedMemoryBudget&) = delete;
  ScopedMemoryBudget& operator=(const ScopedMemoryBudget&) = delete;

 private:
  std::uint64_t previous_;
};

}  // namespace sfgmp
