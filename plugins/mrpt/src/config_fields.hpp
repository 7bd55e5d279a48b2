#pragma once
/// \file config_fields.hpp
/// \brief MRPT `.ini` load / save / dump of an options struct, generated from its option table
/// (sfgmp/option_table.hpp), for the plugin's CLoadableOptions: keys are the table's camelCase
/// names (nested fields "outer.inner"), values the table's text form. A malformed or
/// out-of-range value is an InvalidArgument naming section, key and value, never a silent 0.

#include "config_parsing.hpp"

#include "sfgmp/option_table.hpp"

#include <mrpt/config/CConfigFileBase.h>

#include <iomanip>
#include <ostream>
#include <string>
#include <type_traits>

namespace sfgmp::mrpt::detail {

/// \brief The value of `key` with an inline comment (`; ...`, `# ...`, `// ...`) removed; a
/// bracketed value `[a b; c d]` (MRPT's matrix form) is returned without its brackets.
inline std::string iniValue(const CConfigFileBase& s, const std::string& section,
                            const std::string& key) {
  std::string v = s.read_string(section, key, "", false);
  auto trim = [](std::string& t) {
    const auto a = t.find_first_not_of(" \t\r\n");
    const auto b = t.find_last_not_of(" \t\r\n");
    t = a == std::string::npos ? std::string() : t.substr(a, b - a + 1);
  };
  trim(v);
  if (!v.empty() && v.front() == '[') {
    const auto close = v.find(']');
    if (close == std::string::npos)
      throw InvalidArgument(where(section, key) + " = '" + v + "': missing ']'");
    v = v.substr(1, close - 1);
  } else {
    std::size_t cut = v.size();
    for (const char* mark : {";", "#", "//"}) cut = std::min(cut, v.find(mark));
    v = v.substr(0, cut);
  }
  trim(v);
  return v;
}

/// \brief The `.ini` form of a leaf value: toText(), bracketed when it holds rows.
template <class M>
std::string iniText(const M& value) {
  std::string t = toText(value);
  if (t.find(';') != std::string::npos) t = "[" + t + "]";
  return t;
}

/// \brief Reads every key of T's table present in `section` into `options` (absent keys keep
/// their values), then validates it; errors name the section. `skip` lists paths the caller
/// reads itself.
template <class T>
void loadFields(const CConfigFileBase& source, const std::string& section, T& options,
                const std::initializer_list<const char*>& skip = {}) {
  forEachLeaf(options, [&](const std::string& path, const FieldInfo&, auto& value) {
    for (const char* s : skip)
      if (path == s) return;
    const std::string text = iniValue(source, section, path);
    if (!text.empty()) fromText(text, value, where(section, path));
  });
  inSection(section, [&] { validateFields(options); });
}

/// \brief Writes every field of `options` to `section`.
template <class T>
void saveFields(CConfigFileBase& target, const std::string& section, const T& options) {
  forEachLeaf(options, [&](const std::string& path, const FieldInfo&, const auto& value) {
    target.write(section, path, iniText(value));
  });
}

/// \brief True when every leaf of `a` equals the same leaf of `b` (nested tables recursively):
/// whether what was computed from options (the sensor model, the boundary points) still holds.
/// Cheap enough for a particle filter's every update (no text). Numbers, booleans and enums.
template <class T>
bool sameFields(const T& a, const T& b) {
  bool same = true;
  OptionTable<T>::visit([&](const auto& fld) {
    const auto& x = a.*(fld.member);
    const auto& y = b.*(fld.member);
    using M = std::decay_t<decltype(x)>;
    if constexpr (HasOptionTable<M>::value) {
      same = same && sameFields(x, y);
    } else {
      static_assert(std::is_arithmetic_v<M> || std::is_enum_v<M>,
                    "sameFields: numbers, booleans and enums only");
      same = same && x == y;
    }
  });
  return same;
}

/// \brief Writes every field as MRPT's dumpToTextStream does: "name = value // doc [unit]".
template <class T>
void dumpFields(std::ostream& out, const T& options) {
  forEachLeaf(options, [&](const std::string& path, const FieldInfo& info, const auto& value) {
    out << std::left << std::setw(39) << path << " = " << std::setw(12) << iniText(value)
        << " // " << info.doc;
    if (*info.unit) out << " [" << info.unit << "]";
    out << "\n";
  });
}

}  // namespace sfgmp::mrpt::detail
