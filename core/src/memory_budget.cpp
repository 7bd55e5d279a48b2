/// \file memory_budget.cpp
/// \brief The process-wide memory budget.

#include "sfgmp/memory_budget.hpp"

#include <unistd.h>

#include <atomic>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace sfgmp {
namespace {

std::atomic<std::uint64_t>& budgetStorage() {
  static std::atomic<std::uint64_t> budget{0};  // 0: the default
  return budget;
}

}  // namespace

std::uint64_t physicalMemory() {
  const long pages = sysconf(_SC_PHYS_PAGES);
  const long pageSize = sysconf(_SC_PAGESIZE);
  if (pages <= 0 || pageSize <= 0) return 0;
  return static_cast<std::uint64_t>(pages) * static_cast<std::uint64_t>(pageSize);
}

std::uint64_t defaultMemoryBudget() {
  if (const char* env = std::getenv("SFGMP_MAX_MEMORY"); env != nullptr && *env != '\0')
    return parseByteSize(env, "SFGMP_MAX_MEMORY");
  const std::uint64_t ram = physicalMemory();
  return ram > 0 ? ram / 2 : (std::uint64_t{8} << 30);
}

std::uint64_t memoryBudget() {
  const std::uint64_t b = budgetStorage().load(std::memory_order_relaxed);
  return b > 0 ? b : defaultMemoryBudget();
}

void setMemoryBudget(std::uint64_t bytes) {
  budgetStorage().store(bytes, std::memory_order_relaxed);
}

std::uint64_t parseByteSize(const std::string& text, const std::string& what) {
  auto fail = [&]() -> std::uint64_t {
    throw InvalidArgument(what + ": '" + text +
                          "' is not a byte size (e.g. 6G, 512M, 1.5GiB, 4000000, 50%)");
  };
  std::size_t i = 0;
  while (i < text.size() && std::isspace(static_cast<unsigned char>(text[i]))) ++i;
  const char* begin = text.c_str() + i;
  char* end = nullptr;
  const double value = std::strtod(begin, &end);
  if (end == begin || !std::isfinite(value) || value < 0) return fail();
  std::string unit(end);
  while (!unit.empty() && std::isspace(static_cast<unsigned char>(unit.front()))) unit.erase(0, 1);
  while (!unit.empty() && std::isspace(static_cast<unsigned char>(unit.back()))) unit.pop_back();
  for (char& c : unit) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  double scale = 1;
  if (unit == "%") {
    const std::uint64_t ram = physicalMemory();
    if (ram == 0 || value > 100) return fail();
    return static_cast<std::uint64_t>(value / 100.0 * static_cast<double>(ram));
  }
  if (!unit.empty() && unit.back() == 'B') unit.pop_back();
  if (unit.size() == 2 && unit[1] == 'I') unit.pop_back();
  if (unit.empty()) scale = 1;
  else if (unit == "K") scale = 1024.0;
  else if (unit == "M") scale = 1024.0 * 1024.0;
  else if (unit == "G") scale = 1024.0 * 1024.0 * 1024.0;
  else if (unit == "T") scale = 1024.0 * 1024.0 * 1024.0 * 1024.0;
  else return fail();
  const double bytes = value * scale;
  if (bytes >= 1.8e19) return fail();
  return static_cast<std::uint64_t>(bytes);
}

std::string formatBytes(double bytes) {
  static const char* units[] = {"B", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB"};
  int u = 0;
  while (bytes >= 1024.0 && u < 6) {
    bytes /= 1024.0;
    ++u;
  }
  char buf[64];
  if (u == 0) std::snprintf(buf, sizeof buf, "%.0f B", bytes);
  else std::snprintf(buf, sizeof buf, "%.3g %s", bytes, units[u]);
  return buf;
}

std::string formatCount(double count) {
  char buf[64];
  if (std::fabs(count) < 1e6) std::snprintf(buf, sizeof buf, "%.0f", count);
  else std::snprintf(buf, sizeof buf, "%.3g", count);
  return buf;
}

void checkMemory(double count, double elementBytes, const std::string& what) {
  const double bytes = count * elementBytes;
  const double budget = static_cast<double>(memoryBudget());
  if (!(count >= 0) || !(bytes <= budget))
    throw ResourceLimit(what + ": " + formatCount(count) + " x " + formatBytes(elementBytes) +
                        " = " + formatBytes(bytes) + " would exceed the memory budget of " +
                        formatBytes(budget) +
                        " (--max-memory, SFGMP_MAX_MEMORY or sfgmp.set_memory_budget)");
}

ScopedMemoryBudget::ScopedMemoryBudget(std::uint64_t bytes)
    : previous_(budgetStorage().load(std::memory_order_relaxed)) {
  setMemoryBudget(bytes);
}

ScopedMemoryBudget::~ScopedMemoryBudget() { setMemoryBudget(previous_); }

}  // namespace sfgmp
