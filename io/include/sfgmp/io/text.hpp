#pragma once
/// \file text.hpp
/// \brief Text file helpers: strict, locale-independent number parsing and splitting, shared by
/// the text formats of io (CARMEN logs, CSV) and by the plugins' readers.

#include <charconv>
#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

namespace sfgmp::io {

/// \brief Parses the whole of `text` as a finite double ("1", "-2.5e3", "+4"); false otherwise
/// (empty, trailing characters, nan, inf, out of range).
inline bool parseFinite(std::string_view text, double& out) {
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  if (text.empty()) return false;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, out);
  return ec == std::errc() && ptr == end && std::isfinite(out);
}

/// \brief Parses the whole of `text` as a base-10 integer; false otherwise.
inline bool parseInteger(std::string_view text, long long& out) {
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  if (text.empty()) return false;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, out);
  return ec == std::errc() && ptr == end;
}

/// \brief Splits `line` at runs of spaces/tabs into `tokens` (views into `line`; reuses capacity).
inline void splitWhitespace(std::string_view line, std::vector<std::string_view>& tokens) {
  tokens.clear();
  std::size_t i = 0;
  const std::size_t n = line.size();
  while (i < n) {
    while (i < n && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r' || line[i] == '\f' ||
                     line[i] == '\v'))
      ++i;
    if (i >= n) break;
    const std::size_t start = i;
    while (i < n && !(line[i] == ' ' || line[i] == '\t' || line[i] == '\r' || line[i] == '\f' ||
                      line[i] == '\v'))
      ++i;
    tokens.push_back(line.substr(start, i - start));
  }
}

/// \brief `text` without leading and trailing spaces, tabs and carriage returns.
inline std::string_view trim(std::string_view text) {
  while (!text.empty() && (text.front() == ' ' || text.front() == '\t' || text.front() == '\r'))
    text.remove_prefix(1);
  while (!text.empty() && (text.back() == ' ' || text.back() == '\t' || text.back() == '\r'))
    text.remove_suffix(1);
  return text;
}

/// \brief A token quoted for an error message, shortened when long.
inline std::string quoteToken(std::string_view token) {
  std::string out = "'";
  if (token.size() > 40) {
    out.append(token.substr(0, 37));
    out += "...";
  } else {
    out.append(token);
  }
  for (char& c : out)
    if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) >= 0x7f) c = '?';
  out += "'";
  return out;
}

/// \brief Shortest decimal text that reads back as exactly `v`.
inline void appendShortest(std::string& out, double v) {
  char buf[32];
  const auto [ptr, ec] = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, ec == std::errc() ? static_cast<std::size_t>(ptr - buf) : 0);
}

}  // namespace sfgmp::io
