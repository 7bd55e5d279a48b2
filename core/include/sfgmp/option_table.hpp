#pragma once
/// \file option_table.hpp
/// \brief One field table per options struct: name, unit, documentation and range of every
/// field (its default is the value in a default-constructed struct).
///
/// An options struct declares its members with in-class defaults, then its table:
///
///     template <>
///     struct OptionTable<CostFieldOptions> {
///       static constexpr const char* name = "CostFieldOptions";
///       template <class V>
///       static void visit(V&& v) {
///         v(field("epsilon", &CostFieldOptions::epsilon, "m", "safety buffer of Eq. (19)")
///               .positive());
///         v(field("resolution", &CostFieldOptions::resolution, "m", "...").nonNegative());
///       }
///     };
///
/// Everything else is generated from the table, so a field is written once:
///  - validateFields(): the range checks of validate(), with one message format;
///  - toText / fromText and forEachLeaf(): the text form of every field, which the CLI
///    (`--kebab-name`), the MRPT `.ini` (camelCase keys), file headers and JSON use;
///  - the Python binder (snake_case attributes with the doc, unit, range and default in the
///    class docstring).
/// Nested options (a member whose type has a table) are visited recursively; their leaves are
/// named by a dotted path ("path.kernel.lengthScale").

#include "sfgmp/types.hpp"

#include <Eigen/Core>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace sfgmp {

/// \brief The table of options struct T (specialised next to T; see the file comment).
template <class T>
struct OptionTable;

/// \brief True when OptionTable<T> is defined.
template <class T, class = void>
struct HasOptionTable : std::false_type {};
template <class T>
struct HasOptionTable<T, std::void_t<decltype(OptionTable<T>::name)>> : std::true_type {};

/// \brief The names of an enum's values (specialised next to the enum): a static constexpr
/// array `values` of {value, "name"} pairs; the first name of a value is the canonical one.
template <class E>
struct EnumNames;

/// \brief What a table says of one field, whatever its type.
struct FieldInfo {
  const char* name = "";  ///< camelCase: the C++ member, the `.ini` key, the JSON key
  const char* unit = "";  ///< unit ("m", "s", "1/m^2", "m^2"); "" when dimensionless
  const char* doc = "";   ///< what the field means, one sentence
  double lo = -std::numeric_limits<double>::infinity();  ///< lower bound of a number
  double hi = std::numeric_limits<double>::infinity();   ///< upper bound of a number
  bool loOpen = false;    ///< lo itself is excluded
  bool hiOpen = false;    ///< hi itself is excluded
  bool zeroMeansAuto = false;  ///< 0 is accepted whatever the range ("0: automatic")
  bool allowInfinite = false;  ///< a double may be +-inf (else it must be finite)

  /// \brief True when the number v is inside the range.
  bool accepts(double v) const {
    if (std::isnan(v)) return false;
    if (zeroMeansAuto && v == 0) return true;
    if (!allowInfinite && !std::isfinite(v)) return false;
    if (loOpen ? !(v > lo) : !(v >= lo)) return false;
    if (hiOpen ? !(v < hi) : !(v <= hi)) return false;
    return true;
  }
  /// \brief The range in words: "> 0", "in [0, 1]", ">= 2 or 0 (automatic)"; "" when unbounded.
  std::string rangeText() const;
};

/// \brief A field of table T: its FieldInfo and the member it describes.
template <class T, class M>
struct Field {
  FieldInfo info;    ///< name, unit, doc, range
  M T::*member;      ///< the member

  /// \brief Values must be > 0.
  Field& positive() { return bound(0, true, std::numeric_limits<double>::infinity(), false); }
  /// \brief Values must be >= 0.
  Field& nonNegative() { return atLeast(0); }
  /// \brief Values must be >= lo.
  Field& atLeast(double lo) { return bound(lo, false, std::numeric_limits<double>::infinity(), false); }
  /// \brief Values must be in [lo, hi].
  Field& inRange(double lo, double hi) { return bound(lo, false, hi, false); }
  /// \brief Values must be in [lo, hi).
  Field& inRightOpenRange(double lo, double hi) { return bound(lo, false, hi, true); }
  /// \brief Values must be in (lo, hi].
  Field& inLeftOpenRange(double lo, double hi) { return bound(lo, true, hi, false); }
  /// \brief Values must be in (lo, hi).
  Field& inOpenRange(double lo, double hi) { return bound(lo, true, hi, true); }
  /// \brief 0 is accepted too, meaning "automatic" (the doc says what it resolves to).
  Field& orZero() {
    info.zeroMeansAuto = true;
    return *this;
  }
  /// \brief +-inf is accepted.
  Field& orInfinite() {
    info.allowInfinite = true;
    return *this;
  }

 private:
  Field& bound(double lo, bool loOpen, double hi, bool hiOpen) {
    info.lo = lo;
    info.loOpen = loOpen;
    info.hi = hi;
    info.hiOpen = hiOpen;
    return *this;
  }
};

/// \brief Starts the table entry of member `member` of T.
template <class T, class M>
Field<T, M> field(const char* name, M T::*member, const char* unit, const char* doc) {
  Field<T, M> f{FieldInfo{}, member};
  f.info.name = name;
  f.info.unit = unit;
  f.info.doc = doc;
  return f;
}

namespace detail {

template <class M>
struct VecTraits : std::false_type {};
template <int D>
struct VecTraits<Eigen::Matrix<double, D, 1>> : std::true_type {
  static constexpr int dim = D;
};
template <class M>
struct SquareTraits : std::false_type {};
template <int D>
struct SquareTraits<Eigen::Matrix<double, D, D>> : std::bool_constant<(D > 1)> {
  static constexpr int dim = D;
};
template <class M>
struct PointListTraits : std::false_type {};
template <int D>
struct PointListTraits<std::vector<Eigen::Matrix<double, D, 1>>> : std::true_type {
  static constexpr int dim = D;
};
template <class M>
struct OptionalVecTraits : std::false_type {};
template <int D>
struct OptionalVecTraits<std::optional<Eigen::Matrix<double, D, 1>>> : std::true_type {
  static constexpr int dim = D;
};
template <class M>
struct BoxTraits : std::false_type {};
template <int D>
struct BoxTraits<Box<D>> : std::true_type {
  static constexpr int dim = D;
};
template <class M>
struct OptionalBoxTraits : std::false_type {};
template <int D>
struct OptionalBoxTraits<std::optional<Box<D>>> : std::true_type {
  static constexpr int dim = D;
};
template <class M>
struct PointSetTraits : std::false_type {};
template <int D>
struct PointSetTraits<Eigen::Matrix<double, Eigen::Dynamic, D, Eigen::RowMajor>> : std::true_type {
  static constexpr int dim = D;
};

/// "%.17g": a double that reads back to the same bits.
std::string exactNumber(double v);
/// "%.6g": a human-sized number for messages.
std::string shortNumber(double v);
/// Parses a finite double or throws InvalidArgument "<what> = '<text>': expected a number".
double parseNumber(const std::string& text, const std::string& what, bool allowInfinite = false);
/// Parses an integer in [lo, hi].
long long parseInteger(const std::string& text, const std::string& what, long long lo,
                       long long hi);
/// Parses an unsigned 64-bit integer.
std::uint64_t parseUnsigned(const std::string& text, const std::string& what);
/// Parses true/false/1/0/yes/no/on/off.
bool parseBool(const std::string& text, const std::string& what);
/// Splits "a, b c" on commas and white space into numbers (empty items rejected).
std::vector<double> parseNumberList(const std::string& text, const std::string& what);
/// Splits "a;b;c" on semicolons.
std::vector<std::string> splitRows(const std::string& text);
/// Splits "a, b,c" on commas into trimmed words (empty items rejected; "" gives none).
std::vector<std::string> parseWordList(const std::string& text, const std::string& what);
/// "x,y,z" of the numbers.
std::string joinNumbers(const double* v, int n);
/// Throws InvalidArgument "<what> = '<text>': expected one of a, b, c".
[[noreturn]] void badChoice(const std::string& text, const std::string& what,
                            const std::vector<std::string>& choices);

}  // namespace detail

/// \brief The canonical name of an enum value (EnumNames<E>).
template <class E>
std::string enumName(E value) {
  for (const auto& [v, name] : EnumNames<E>::values)
    if (v == value) return name;
  return std::to_string(static_cast<long long>(value));
}

/// \brief The value of an enum from any of its names; throws InvalidArgument naming `what`,
/// the text and the valid names.
template <class E>
E enumFromName(const std::string& text, const std::string& what) {
  for (const auto& [v, name] : EnumNames<E>::values)
    if (text == name) return v;
  std::vector<std::string> choices;
  for (const auto& [v, name] : EnumNames<E>::values)
    if (enumName(v) == name) choices.emplace_back(name);
  detail::badChoice(text, what, choices);
}

/// \brief The canonical names of an enum's values, in table order.
template <class E>
std::vector<std::string> enumChoices() {
  std::vector<std::string> out;
  for (const auto& [v, name] : EnumNames<E>::values)
    if (enumName(v) == name) out.emplace_back(name);
  return out;
}

/// \brief True for the member types a table leaf can have (numbers, bool, string, enums with
/// EnumNames, Vec<D>, D x D matrices, point lists, optional points, boxes, optional boxes, int
/// lists, string lists, point sets); a member whose type has its own OptionTable is a nested
/// table, not a leaf.
template <class M>
constexpr bool isLeafType() {
  return std::is_same_v<M, bool> || std::is_same_v<M, int> || std::is_same_v<M, long> ||
         std::is_same_v<M, long long> || std::is_same_v<M, std::uint64_t> ||
         std::is_same_v<M, std::uint32_t> ||
         std::is_same_v<M, double> || std::is_same_v<M, std::string> || std::is_enum_v<M> ||
         detail::VecTraits<M>::value || detail::SquareTraits<M>::value ||
         detail::PointListTraits<M>::value || detail::OptionalVecTraits<M>::value ||
         detail::BoxTraits<M>::value || detail::OptionalBoxTraits<M>::value ||
         detail::PointSetTraits<M>::value || std::is_same_v<M, std::vector<int>> ||
         std::is_same_v<M, std::vector<std::string>>;
}

/// \brief The text form of a leaf value: numbers exactly ("%.17g"), bools true/false, enums by
/// name, points "x,y[,z]", matrices and point lists row by row "a,b;c,d", an empty optional
/// "none", a box "lo_x,lo_y;hi_x,hi_y", lists "a,b,c".
template <class M>
std::string toText(const M& value) {
  using namespace detail;
  if constexpr (std::is_same_v<M, bool>) {
    return value ? "true" : "false";
  } else if constexpr (std::is_enum_v<M>) {
    return enumName(value);
  } else if constexpr (std::is_same_v<M, double>) {
    return exactNumber(value);
  } else if constexpr (std::is_integral_v<M>) {
    return std::to_string(value);
  } else if constexpr (std::is_same_v<M, std::string>) {
    return value;
  } else if constexpr (VecTraits<M>::value) {
    return joinNumbers(value.data(), VecTraits<M>::dim);
  } else if constexpr (SquareTraits<M>::value) {
    constexpr int D = SquareTraits<M>::dim;
    std::string s;
    for (int r = 0; r < D; ++r) {
      const Eigen::Matrix<double, D, 1> row = value.row(r).transpose();
      s += (r ? ";" : "") + joinNumbers(row.data(), D);
    }
    return s;
  } else if constexpr (PointListTraits<M>::value) {
    std::string s;
    for (std::size_t i = 0; i < value.size(); ++i)
      s += (i ? ";" : "") + joinNumbers(value[i].data(), PointListTraits<M>::dim);
    return s;
  } else if constexpr (PointSetTraits<M>::value) {
    constexpr int D = PointSetTraits<M>::dim;
    std::string s;
    for (Eigen::Index i = 0; i < value.rows(); ++i) {
      const Eigen::Matrix<double, D, 1> row = value.row(i).transpose();
      s += (i ? ";" : "") + joinNumbers(row.data(), D);
    }
    return s;
  } else if constexpr (OptionalVecTraits<M>::value) {
    return value ? joinNumbers(value->data(), OptionalVecTraits<M>::dim) : std::string("none");
  } else if constexpr (BoxTraits<M>::value) {
    constexpr int D = BoxTraits<M>::dim;
    return joinNumbers(value.lo.data(), D) + ";" + joinNumbers(value.hi.data(), D);
  } else if constexpr (OptionalBoxTraits<M>::value) {
    return value ? toText(*value) : std::string("none");
  } else if constexpr (std::is_same_v<M, std::vector<int>>) {
    std::string s;
    for (std::size_t i = 0; i < value.size(); ++i) s += (i ? "," : "") + std::to_string(value[i]);
    return s;
  } else if constexpr (std::is_same_v<M, std::vector<std::string>>) {
    std::string s;
    for (std::size_t i = 0; i < value.size(); ++i) s += (i ? "," : "") + value[i];
    return s;
  } else {
    static_assert(isLeafType<M>(), "toText: unsupported option type");
    return {};
  }
}

/// \brief Parses the text form of toText() (points and numbers may also be separated by
/// spaces) into `out`; throws InvalidArgument "<what> = '<text>': expected ..." on malformed
/// text. Ranges are not checked here (validateFields does).
template <class M>
void fromText(const std::string& text, M& out, const std::string& what) {
  using namespace detail;
  auto fixedPoint = [&](const std::string& item, double* dst, int n) {
    const std::vector<double> v = parseNumberList(item, what);
    if (static_cast<int>(v.size()) != n)
      throw InvalidArgument(what + " = '" + text + "': expected " + std::to_string(n) +
                            " numbers per point, got " + std::to_string(v.size()));
    for (int i = 0; i < n; ++i) dst[i] = v[static_cast<std::size_t>(i)];
  };
  if constexpr (std::is_same_v<M, bool>) {
    out = parseBool(text, what);
  } else if constexpr (std::is_enum_v<M>) {
    out = enumFromName<M>(text, what);
  } else if constexpr (std::is_same_v<M, double>) {
    out = parseNumber(text, what, /*allowInfinite=*/true);
  } else if constexpr (std::is_same_v<M, std::uint64_t>) {
    out = parseUnsigned(text, what);
  } else if constexpr (std::is_integral_v<M>) {
    out = static_cast<M>(parseInteger(text, what, std::numeric_limits<M>::min(),
                                      std::numeric_limits<M>::max()));
  } else if constexpr (std::is_same_v<M, std::string>) {
    out = text;
  } else if constexpr (VecTraits<M>::value) {
    fixedPoint(text, out.data(), VecTraits<M>::dim);
  } else if constexpr (SquareTraits<M>::value) {
    constexpr int D = SquareTraits<M>::dim;
    const auto rows = splitRows(text);
    if (static_cast<int>(rows.size()) != D)
      throw InvalidArgument(what + " = '" + text + "': expected " + std::to_string(D) +
                            " rows separated by ';'");
    for (int r = 0; r < D; ++r) {
      Eigen::Matrix<double, D, 1> row;
      fixedPoint(rows[static_cast<std::size_t>(r)], row.data(), D);
      out.row(r) = row.transpose();
    }
  } else if constexpr (PointListTraits<M>::value) {
    constexpr int D = PointListTraits<M>::dim;
    M list;
    for (const auto& row : splitRows(text)) {
      Eigen::Matrix<double, D, 1> p;
      fixedPoint(row, p.data(), D);
      list.push_back(p);
    }
    out = std::move(list);
  } else if constexpr (PointSetTraits<M>::value) {
    constexpr int D = PointSetTraits<M>::dim;
    const auto rows = splitRows(text);
    M set(static_cast<Eigen::Index>(rows.size()), D);
    for (std::size_t i = 0; i < rows.size(); ++i) {
      Eigen::Matrix<double, D, 1> p;
      fixedPoint(rows[i], p.data(), D);
      set.row(static_cast<Eigen::Index>(i)) = p.transpose();
    }
    out = std::move(set);
  } else if constexpr (OptionalVecTraits<M>::value) {
    if (text == "none" || text == "None" || text.empty()) {
      out.reset();
    } else {
      Eigen::Matrix<double, OptionalVecTraits<M>::dim, 1> p;
      fixedPoint(text, p.data(), OptionalVecTraits<M>::dim);
      out = p;
    }
  } else if constexpr (BoxTraits<M>::value) {
    constexpr int D = BoxTraits<M>::dim;
    const auto rows = splitRows(text);
    if (rows.size() != 2)
      throw InvalidArgument(what + " = '" + text + "': expected lo;hi corners");
    fixedPoint(rows[0], out.lo.data(), D);
    fixedPoint(rows[1], out.hi.data(), D);
  } else if constexpr (OptionalBoxTraits<M>::value) {
    if (text == "none" || text == "None" || text.empty()) {
      out.reset();
    } else {
      Box<OptionalBoxTraits<M>::dim> box;
      fromText(text, box, what);
      out = box;
    }
  } else if constexpr (std::is_same_v<M, std::vector<std::string>>) {
    out = parseWordList(text, what);
  } else if constexpr (std::is_same_v<M, std::vector<int>>) {
    std::vector<int> v;
    for (double d : parseNumberList(text, what)) {
      if (d != std::floor(d) || std::fabs(d) > std::numeric_limits<int>::max())
        throw InvalidArgument(what + " = '" + text + "': expected integers");
      v.push_back(static_cast<int>(d));
    }
    out = std::move(v);
  } else {
    static_assert(isLeafType<M>(), "fromText: unsupported option type");
  }
}

namespace detail {

template <class M>
bool allFinite(const M& v) {
  if constexpr (VecTraits<M>::value || SquareTraits<M>::value || PointSetTraits<M>::value) {
    return v.allFinite();
  } else if constexpr (PointListTraits<M>::value) {
    for (const auto& p : v)
      if (!p.allFinite()) return false;
    return true;
  } else if constexpr (OptionalVecTraits<M>::value) {
    return !v || v->allFinite();
  } else if constexpr (BoxTraits<M>::value) {
    return v.lo.allFinite() && v.hi.allFinite();
  } else if constexpr (OptionalBoxTraits<M>::value) {
    return !v || allFinite(*v);
  } else {
    return true;
  }
}

/// A box, or an optional box when it is set, whose lo is above its hi on some axis.
template <class M>
bool invertedBox(const M& v) {
  if constexpr (BoxTraits<M>::value) {
    return !(v.lo.array() <= v.hi.array()).all();
  } else if constexpr (OptionalBoxTraits<M>::value) {
    return v && invertedBox(*v);
  } else {
    return false;
  }
}

}  // namespace detail

/// \brief Calls f(path, info, value) for every leaf of `options` (nested tables recursively,
/// their leaves named "outer.inner"), in table order. Works on const and non-const structs.
template <class T, class F>
void forEachLeaf(T& options, F&& f, const std::string& prefix = "") {
  using Plain = std::remove_const_t<T>;
  OptionTable<Plain>::visit([&](const auto& fld) {
    auto& value = options.*(fld.member);
    using M = std::remove_const_t<std::remove_reference_t<decltype(value)>>;
    const std::string path = prefix + fld.info.name;
    if constexpr (HasOptionTable<M>::value) {
      forEachLeaf(value, f, path + ".");
    } else {
      f(path, fld.info, value);
    }
  });
}

/// \brief Checks every field of `options` against its table: numbers in range (and finite
/// unless allowed), points and matrices finite, boxes (optional ones when set) finite with
/// lo <= hi; nested tables recursively. Throws InvalidArgument "<owner>::<path> must be
/// <range>, got <value>".
template <class T>
void validateFields(const T& options, const std::string& owner = OptionTable<T>::name) {
  forEachLeaf(options, [&](const std::string& path, const FieldInfo& info, const auto& value) {
    using M = std::decay_t<decltype(value)>;
    if constexpr (std::is_arithmetic_v<M> && !std::is_same_v<M, bool>) {
      if (!info.accepts(static_cast<double>(value)))
        throw InvalidArgument(owner + "::" + path + " must be " + info.rangeText() + ", got " +
                              detail::shortNumber(static_cast<double>(value)));
    } else if constexpr (std::is_same_v<M, std::vector<int>>) {
      for (int v : value)
        if (!info.accepts(v))
          throw InvalidArgument(owner + "::" + path + " entries must be " + info.rangeText() +
                                ", got " + std::to_string(v));
    } else if constexpr (std::is_enum_v<M>) {
      bool known = false;
      for (const auto& entry : EnumNames<M>::values) known = known || entry.first == value;
      if (!known)
        throw InvalidArgument(owner + "::" + path + " has no valid value (" +
                              std::to_string(static_cast<long long>(value)) + ")");
    } else if (!detail::allFinite(value)) {
      throw InvalidArgument(owner + "::" + path + " is not finite");
    } else if (detail::invertedBox(value)) {
      throw InvalidArgument(owner + "::" + path + " must be a box with lo <= hi, got " +
                            toText(value));
    }
  });
}

/// \brief Sets the leaf at `path` (dotted, camelCase) of `options` from its text form; returns
/// false when no leaf has that path. Malformed text throws InvalidArgument naming `what`.
template <class T>
bool setFieldText(T& options, const std::string& path, const std::string& text,
                  const std::string& what) {
  bool found = false;
  forEachLeaf(options, [&](const std::string& p, const FieldInfo&, auto& value) {
    if (!found && p == path) {
      fromText(text, value, what);
      found = true;
    }
  });
  return found;
}

/// \brief The leaf paths of T's table, in order.
template <class T>
std::vector<std::string> fieldPaths() {
  std::vector<std::string> out;
  const T defaults{};
  forEachLeaf(defaults, [&](const std::string& p, const FieldInfo&, const auto&) {
    out.push_back(p);
  });
  return out;
}

/// \brief Every leaf as "path = text" lines (the MRPT `.ini` / file-header form).
template <class T>
std::string fieldsToText(const T& options) {
  std::string s;
  forEachLeaf(options, [&](const std::string& p, const FieldInfo&, const auto& value) {
    s += p + " = " + toText(value) + "\n";
  });
  return s;
}

/// \brief Parses fieldsToText()'s form back into `options` (missing keys keep their values;
/// an unknown key or a malformed line throws InvalidArgument naming `what` and the line).
template <class T>
void fieldsFromText(const std::string& text, T& options, const std::string& what) {
  std::size_t pos = 0;
  int line = 0;
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    std::string row = text.substr(pos, end - pos);
    pos = end + 1;
    ++line;
    const auto first = row.find_first_not_of(" \t\r");
    if (first == std::string::npos || row[first] == '#') continue;
    const auto eq = row.find('=');
    if (eq == std::string::npos)
      throw InvalidArgument(what + ": line " + std::to_string(line) + " '" + row +
                            "' is not 'key = value'");
    auto trim = [](std::string s) {
      const auto a = s.find_first_not_of(" \t\r");
      const auto b = s.find_last_not_of(" \t\r");
      return a == std::string::npos ? std::string() : s.substr(a, b - a + 1);
    };
    const std::string key = trim(row.substr(0, eq));
    const std::string value = trim(row.substr(eq + 1));
    if (!setFieldText(options, key, value, what + ": " + key))
      throw InvalidArgument(what + ": line " + std::to_string(line) + ": unknown option '" +
                            key + "' of " + OptionTable<T>::name);
  }
}

/// \brief "learningRate" -> "learning_rate" (Python attribute names; a Python keyword such as
/// "lambda" gets a trailing underscore).
std::string snakeCase(const std::string& camel);
/// \brief "learningRate" -> "learning-rate", "path.kernel.lengthScale" ->
/// "path.kernel.length-scale" (command-line option names).
std::string kebabCase(const std::string& camel);

}  // namespace sfgmp
