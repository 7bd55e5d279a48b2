#pragma once
/// \file options_json.hpp
/// \brief JSON of an options struct, generated from its option table (sfgmp/option_table.hpp):
/// an object with the table's camelCase names as keys, nested tables as nested objects,
/// numbers and bools as JSON values, enums by name, points and matrices as arrays, an empty
/// optional as null. Header-only; the includer links nlohmann_json.

#include "sfgmp/option_table.hpp"

#include <nlohmann/json.hpp>

#include <string>

namespace sfgmp::io {

namespace detail {

template <class M>
nlohmann::json leafToJson(const M& value) {
  using namespace sfgmp::detail;
  if constexpr (std::is_same_v<M, bool> || std::is_arithmetic_v<M> ||
                std::is_same_v<M, std::string> || std::is_same_v<M, std::vector<int>>) {
    return value;
  } else if constexpr (std::is_enum_v<M>) {
    return enumName(value);
  } else if constexpr (VecTraits<M>::value) {
    return std::vector<double>(value.data(), value.data() + VecTraits<M>::dim);
  } else if constexpr (OptionalVecTraits<M>::value) {
    if (!value) return nullptr;
    return std::vector<double>(value->data(), value->data() + OptionalVecTraits<M>::dim);
  } else if constexpr (SquareTraits<M>::value || PointSetTraits<M>::value) {
    nlohmann::json rows = nlohmann::json::array();
    for (Eigen::Index r = 0; r < value.rows(); ++r) {
      std::vector<double> row(static_cast<std::size_t>(value.cols()));
      for (Eigen::Index c = 0; c < value.cols(); ++c) row[static_cast<std::size_t>(c)] = value(r, c);
      rows.push_back(row);
    }
    return rows;
  } else if constexpr (PointListTraits<M>::value) {
    nlohmann::json rows = nlohmann::json::array();
    for (const auto& p : value) rows.push_back(std::vector<double>(p.data(), p.data() + p.size()));
    return rows;
  } else if constexpr (BoxTraits<M>::value) {
    constexpr int D = BoxTraits<M>::dim;
    return {{"lo", std::vector<double>(value.lo.data(), value.lo.data() + D)},
            {"hi", std::vector<double>(value.hi.data(), value.hi.data() + D)}};
  } else {
    static_assert(isLeafType<M>(), "optionsToJson: unsupported option type");
    return nullptr;
  }
}

// JSON back to text for fromText(): the one parser of option values.
inline std::string jsonToText(const nlohmann::json& j) {
  if (j.is_null()) return "none";
  if (j.is_string()) return j.get<std::string>();
  if (j.is_boolean()) return j.get<bool>() ? "true" : "false";
  if (j.is_number_unsigned()) return std::to_string(j.get<std::uint64_t>());
  if (j.is_number_integer()) return std::to_string(j.get<std::int64_t>());
  if (j.is_number()) return sfgmp::detail::exactNumber(j.get<double>());
  if (j.is_object() && j.contains("lo") && j.contains("hi"))
    return jsonToText(j.at("lo")) + ";" + jsonToText(j.at("hi"));
  if (j.is_array()) {
    std::string s;
    const bool rows = !j.empty() && j.front().is_array();
    for (std::size_t i = 0; i < j.size(); ++i) s += (i ? (rows ? ";" : ",") : "") + jsonToText(j[i]);
    return s;
  }
  throw InvalidArgument("options JSON: unexpected value " + j.dump());
}

}  // namespace detail

/// \brief The options as a JSON object (see the file comment).
template <class T>
nlohmann::json optionsToJson(const T& options) {
  nlohmann::json out = nlohmann::json::object();
  OptionTable<T>::visit([&](const auto& f) {
    const auto& value = options.*(f.member);
    using M = std::decay_t<decltype(value)>;
    if constexpr (HasOptionTable<M>::value)
      out[f.info.name] = optionsToJson(value);
    else
      out[f.info.name] = detail::leafToJson(value);
  });
  return out;
}

/// \brief Reads the fields present in `j` into `options` (absent fields keep their values);
/// an unknown key or a malformed value throws InvalidArgument naming `what` and the key.
template <class T>
void optionsFromJson(const nlohmann::json& j, T& options, const std::string& what) {
  if (!j.is_object())
    throw InvalidArgument(what + ": expected a JSON object of " + OptionTable<T>::name);
  for (auto it = j.begin(); it != j.end(); ++it) {
    bool known = false;
    OptionTable<T>::visit([&](const auto& f) {
      if (known || it.key() != f.info.name) return;
      known = true;
      auto& value = options.*(f.member);
      using M = std::decay_t<decltype(value)>;
      if constexpr (HasOptionTable<M>::value)
        optionsFromJson(it.value(), value, what + "." + it.key());
      else
        fromText(detail::jsonToText(it.value()), value, what + "." + it.key());
    });
    if (!known)
      throw InvalidArgument(what + ": unknown option '" + it.key() + "' of " +
                            OptionTable<T>::name);
  }
}

}  // namespace sfgmp::io
