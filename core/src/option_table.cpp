/// \file option_table.cpp
/// \brief Text forms, ranges and names of option-table fields.

#include "sfgmp/option_table.hpp"

#include "sfgmp/names.hpp"

#include <cctype>
#include <cerrno>

namespace sfgmp {

std::string FieldInfo::rangeText() const {
  using detail::shortNumber;
  const bool hasLo = std::isfinite(lo), hasHi = std::isfinite(hi);
  std::string s;
  if (hasLo && hasHi)
    s = std::string("in ") + (loOpen ? "(" : "[") + shortNumber(lo) + ", " + shortNumber(hi) +
        (hiOpen ? ")" : "]");
  else if (hasLo)
    s = (loOpen ? "> " : ">= ") + shortNumber(lo);
  else if (hasHi)
    s = (hiOpen ? "< " : "<= ") + shortNumber(hi);
  else
    s = allowInfinite ? "a number" : "finite";
  if (zeroMeansAuto) s += " or 0 (automatic)";
  return s;
}

namespace detail {

std::string exactNumber(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  // The shortest form that reads back exactly, for readable files.
  for (int precision = 6; precision < 17; ++precision) {
    char shorter[40];
    std::snprintf(shorter, sizeof shorter, "%.*g", precision, v);
    if (std::strtod(shorter, nullptr) == v) return shorter;
  }
  return buf;
}

std::string shortNumber(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

namespace {

std::string trimmed(const std::string& s) {
  const auto a = s.find_first_not_of(" \t\r\n");
  if (a == std::string::npos) return {};
  const auto b = s.find_last_not_of(" \t\r\n");
  return s.substr(a, b - a + 1);
}

}  // namespace

double parseNumber(const std::string& text, const std::string& what, bool allowInfinite) {
  const std::string t = trimmed(text);
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(t.c_str(), &end);
  if (t.empty() || end == t.c_str() || *end != '\0' || std::isnan(v) ||
      (!allowInfinite && !std::isfinite(v)) || (errno == ERANGE && std::isfinite(v) && v != 0))
    throw InvalidArgument(what + " = '" + text + "': expected a number");
  return v;
}

long long parseInteger(const std::string& text, const std::string& what, long long lo,
                       long long hi) {
  const std::string t = trimmed(text);
  char* end = nullptr;
  errno = 0;
  const long long n = std::strtoll(t.c_str(), &end, 10);
  if (t.empty() || end == t.c_str() || *end != '\0' || errno == ERANGE || n < lo || n > hi)
    throw InvalidArgument(what + " = '" + text + "': expected an integer");
  return n;
}

std::uint64_t parseUnsigned(const std::string& text, const std::string& what) {
  const std::string t = trimmed(text);
  char* end = nullptr;
  errno = 0;
  const unsigned long long n = std::strtoull(t.c_str(), &end, 10);
  if (t.empty() || t[0] == '-' || end == t.c_str() || *end != '\0' || errno == ERANGE)
    throw InvalidArgument(what + " = '" + text + "': expected a non-negative integer");
  return static_cast<std::uint64_t>(n);
}

bool parseBool(const std::string& text, const std::string& what) {
  std::string t = trimmed(text);
  for (char& c : t) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (t == "1" || t == "true" || t == "yes" || t == "on") return true;
  if (t == "0" || t == "false" || t == "no" || t == "off") return false;
  throw InvalidArgument(what + " = '" + text + "': expected true or false");
}

std::vector<std::string> parseWordList(const std::string& text, const std::string& what) {
  std::vector<std::string> out;
  if (trimmed(text).empty()) return out;
  std::size_t pos = 0;
  while (true) {
    const std::size_t comma = text.find(',', pos);
    const std::string item =
        trimmed(text.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos));
    if (item.empty()) throw InvalidArgument(what + " = '" + text + "': empty item in the list");
    out.push_back(item);
    if (comma == std::string::npos) break;
    pos = comma + 1;
  }
  return out;
}

std::vector<double> parseNumberList(const std::string& text, const std::string& what) {
  std::vector<double> out;
  for (const std::string& item : parseWordList(text, what)) {
    std::size_t i = 0;
    while (i < item.size()) {  // "1 2, 3": numbers within an item are separated by spaces
      std::size_t j = i;
      while (j < item.size() && !std::isspace(static_cast<unsigned char>(item[j]))) ++j;
      out.push_back(parseNumber(item.substr(i, j - i), what));
      while (j < item.size() && std::isspace(static_cast<unsigned char>(item[j]))) ++j;
      i = j;
    }
  }
  return out;
}

std::vector<std::string> splitRows(const std::string& text) {
  std::vector<std::string> rows;
  if (trimmed(text).empty()) return rows;
  std::string row;
  for (char c : text) {
    if (c == ';') {
      rows.push_back(row);
      row.clear();
    } else {
      row += c;
    }
  }
  rows.push_back(row);
  return rows;
}

std::string joinNumbers(const double* v, int n) {
  std::string s;
  for (int i = 0; i < n; ++i) s += (i ? "," : "") + exactNumber(v[i]);
  return s;
}

void badChoice(const std::string& text, const std::string& what,
               const std::vector<std::string>& choices) {
  std::string list;
  for (std::size_t i = 0; i < choices.size(); ++i)
    list += (i == 0 ? "" : i + 1 == choices.size() ? " or " : ", ") + choices[i];
  throw InvalidArgument(what + " = '" + text + "': expected " + list + didYouMean(text, choices));
}

}  // namespace detail

std::string snakeCase(const std::string& camel) {
  std::string out;
  for (char c : camel) {
    if (std::isupper(static_cast<unsigned char>(c))) {
      if (!out.empty() && out.back() != '.' && out.back() != '_') out += '_';
      out += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    } else {
      out += c;
    }
  }
  static const char* keywords[] = {"lambda", "from", "global", "import", "class", "def", "in",
                                   "is", "not", "and", "or", "pass", "return", "with", "yield"};
  for (const char* k : keywords)
    if (out == k) return out + "_";
  return out;
}

std::string kebabCase(const std::string& camel) {
  std::string out;
  for (char c : camel) {
    if (std::isupper(static_cast<unsigned char>(c))) {
      if (!out.empty() && out.back() != '.' && out.back() != '-') out += '-';
      out += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    } else {
      out += c;
    }
  }
  return out;
}

}  // namespace sfgmp
