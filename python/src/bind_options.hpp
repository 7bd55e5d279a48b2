#pragma once
/// \file bind_options.hpp
/// \brief Python classes generated from the core option tables (sfgmp/option_table.hpp): one
/// attribute per field, named in snake_case, documented with the table's doc, unit and range;
/// the keyword constructor, repr, dict, copy, equality and pickling come from OptionsBinder.

#include "bind_common.hpp"

#include "sfgmp/option_table.hpp"

#include <deque>
#include <string>

namespace sfgmp::python {

namespace detail {

/// Keeps the generated names and docs alive for as long as the module (pybind11 copies most of
/// them, but not every path does).
inline const char* keep(std::string s) {
  static std::deque<std::string> strings;
  strings.push_back(std::move(s));
  return strings.back().c_str();
}

/// "doc (unit; range)".
inline std::string fieldDoc(const FieldInfo& info) {
  std::string doc = info.doc;
  std::string extra;
  if (*info.unit) extra = info.unit;
  const std::string range = info.rangeText();
  if (range != "finite" && range != "a number") extra += (extra.empty() ? "" : "; ") + range;
  if (!extra.empty()) doc += " (" + extra + ")";
  return doc;
}

}  // namespace detail

/// \brief Binds options struct T as class `name` in `scope` from OptionTable<T>. Nested option
/// structs must be bound before (they appear as attributes of their own class).
template <class T>
py::class_<T> bindOptions(py::handle scope, const std::string& name, const std::string& summary,
                           const char* validateDoc = nullptr) {
  OptionsBinder<T> binder(scope, name, summary);
  OptionTable<T>::visit([&](const auto& f) {
    using M = std::remove_cv_t<std::remove_reference_t<decltype(std::declval<T&>().*(f.member))>>;
    const char* pyName = detail::keep(snakeCase(f.info.name));
    const char* doc = detail::keep(detail::fieldDoc(f.info));
    if constexpr (std::is_enum_v<M>) {
      const std::string what = snakeCase(f.info.name);
      binder.enumField(
          pyName, f.member, [what](const std::string& s) { return enumFromName<M>(s, what); },
          doc);
    } else if constexpr (sfgmp::detail::VecTraits<M>::value) {
      binder.template vecField<sfgmp::detail::VecTraits<M>::dim>(pyName, f.member, doc);
    } else if constexpr (sfgmp::detail::SquareTraits<M>::value) {
      binder.template squareField<sfgmp::detail::SquareTraits<M>::dim>(pyName, f.member, doc);
    } else if constexpr (sfgmp::detail::PointListTraits<M>::value) {
      binder.template pointListField<sfgmp::detail::PointListTraits<M>::dim>(pyName, f.member,
                                                                             doc);
    } else if constexpr (sfgmp::detail::OptionalVecTraits<M>::value) {
      binder.template optionalVecField<sfgmp::detail::OptionalVecTraits<M>::dim>(pyName,
                                                                                 f.member, doc);
    } else if constexpr (sfgmp::detail::PointSetTraits<M>::value) {
      binder.template pointSetField<sfgmp::detail::PointSetTraits<M>::dim>(pyName, f.member,
                                                                           doc);
    } else {
      binder.field(pyName, f.member, doc);  // numbers, bool, str, int lists, nested, boxes
    }
  });
  py::class_<T> cls = binder.finish(validateDoc);
  // The table itself, for tools and tests: [(python name, C++ name, unit, doc, range), ...].
  py::list table;
  OptionTable<T>::visit([&](const auto& f) {
    table.append(py::make_tuple(snakeCase(f.info.name), f.info.name, f.info.unit, f.info.doc,
                                f.info.rangeText()));
  });
  cls.attr("FIELDS") = py::tuple(table);
  return cls;
}

}  // namespace sfgmp::python
