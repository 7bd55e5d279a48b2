#pragma once
/// \file config_parsing.hpp
/// \brief Strict readers of MRPT .ini values (private to the plugin): a malformed or
/// out-of-range value is an InvalidArgument naming section, key and value, never a silent 0.

#include "sfgmp/mrpt/mrpt_namespace.hpp"
#include "sfgmp/types.hpp"

#include <mrpt/config/CConfigFileBase.h>

#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <string>

namespace sfgmp::mrpt::detail {

using ::mrpt::config::CConfigFileBase;

// ---- strict .ini parsing: a malformed value is an error naming section, key and value ----

inline std::string where(const std::string& section, const std::string& key) {
  return "[" + section + "] " + key;
}

inline std::string rawValue(const CConfigFileBase& s, const std::string& section,
                            const std::string& key) {
  return s.read_string_first_word(section, key, "", false);
}

inline double readDouble(const CConfigFileBase& s, const std::string& section,
                         const std::string& key, double fallback) {
  const std::string v = rawValue(s, section, key);
  if (v.empty()) return fallback;
  char* end = nullptr;
  errno = 0;
  const double d = std::strtod(v.c_str(), &end);
  if (end == v.c_str() || *end != '\0' || errno == ERANGE || !std::isfinite(d))
    throw InvalidArgument(where(section, key) + " = '" + v + "' is not a finite number");
  return d;
}

inline long long readInteger(const CConfigFileBase& s, const std::string& section,
                             const std::string& key, long long fallback, long long lo,
                             long long hi) {
  const std::string v = rawValue(s, section, key);
  if (v.empty()) return fallback;
  char* end = nullptr;
  errno = 0;
  const long long n = std::strtoll(v.c_str(), &end, 10);
  if (end == v.c_str() || *end != '\0' || errno == ERANGE || n < lo || n > hi)
    throw InvalidArgument(where(section, key) + " = '" + v + "' is not an integer in [" +
                          std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return n;
}

inline std::uint64_t readSeed(const CConfigFileBase& s, const std::string& section,
                              const std::string& key, std::uint64_t fallback) {
  const std::string v = rawValue(s, section, key);
  if (v.empty()) return fallback;
  char* end = nullptr;
  errno = 0;
  const unsigned long long n = std::strtoull(v.c_str(), &end, 10);
  if (end == v.c_str() || *end != '\0' || errno == ERANGE || v[0] == '-')
    throw InvalidArgument(where(section, key) + " = '" + v + "' is not a non-negative integer");
  return static_cast<std::uint64_t>(n);
}

inline int readInt(const CConfigFileBase& s, const std::string& section, const std::string& key,
                   int fallback) {
  return static_cast<int>(readInteger(s, section, key, fallback, std::numeric_limits<int>::min(),
                                      std::numeric_limits<int>::max()));
}

inline bool readBool(const CConfigFileBase& s, const std::string& section, const std::string& key,
                     bool fallback) {
  const std::string v = rawValue(s, section, key);
  if (v.empty()) return fallback;
  if (v == "1" || v == "true" || v == "TRUE" || v == "True" || v == "yes") return true;
  if (v == "0" || v == "false" || v == "FALSE" || v == "False" || v == "no") return false;
  throw InvalidArgument(where(section, key) + " = '" + v + "' is not a boolean (true/false/1/0)");
}

// Rethrows an InvalidArgument from a validate() with the section prepended.
template <class F>
void inSection(const std::string& section, F&& f) {
  try {
    f();
  } catch (const InvalidArgument& e) {
    throw InvalidArgument("[" + section + "] " + e.what());
  }
}

}  // namespace sfgmp::mrpt::detail
