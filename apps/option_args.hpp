#pragma once
/// \file option_args.hpp
/// \brief Command-line options generated from the core option tables: every field of an
/// options struct becomes `--kebab-name VALUE` (nested fields `--outer.inner-name`), with the
/// table's doc, unit, range and default in `--help`. Values are kept as text and applied to a
/// struct after parsing, so one set of options serves the 2D and the 3D struct.

#include "command.hpp"
#include "sfgmp/option_table.hpp"

#include <CLI/CLI.hpp>

#include <deque>
#include <set>
#include <string>
#include <vector>

namespace sfgmp::cli {

/// \brief The generated options of one command.
class OptionArgs {
 public:
  /// \brief Adds an option for every leaf of T's table to `cmd`, under `group` in `--help`.
  /// `prefix` is prepended to the flag and the path ("rkhs." gives `--rkhs.step-size`);
  /// leaves whose path is in `skip` are left out (the command sets them itself).
  template <class T>
  void add(CLI::App& cmd, const std::string& group, const std::string& prefix = "",
           const std::set<std::string>& skip = {}) {
    const T defaults{};
    forEachLeaf(defaults, [&](const std::string& path, const FieldInfo& info, const auto& value) {
      if (skip.count(path)) return;
      using M = std::decay_t<decltype(value)>;
      entries_.push_back({prefix, path, "--" + kebabCase(prefix + path), {}, nullptr});
      Entry& e = entries_.back();
      std::string help = info.doc;
      if (*info.unit) help += " [" + std::string(info.unit) + "]";
      const std::string range = info.rangeText();
      if (range != "finite" && range != "a number") help += " (" + range + ")";
      std::string type = "NUMBER";
      if constexpr (std::is_same_v<M, bool>) type = "BOOL";
      else if constexpr (std::is_enum_v<M>) type = "CHOICE";
      else if constexpr (std::is_integral_v<M>) type = "INT";
      else if constexpr (std::is_same_v<M, std::string>) type = "TEXT";
      else if constexpr (sfgmp::detail::VecTraits<M>::value ||
                         sfgmp::detail::OptionalVecTraits<M>::value) type = "X,Y[,Z]";
      else if constexpr (sfgmp::detail::BoxTraits<M>::value ||
                         sfgmp::detail::OptionalBoxTraits<M>::value) type = "LO;HI";
      else if constexpr (!std::is_floating_point_v<M>) type = "LIST";
      e.option = cmd.add_option(e.flag, e.text, help)
                     ->group(group)
                     ->type_name(type)
                     ->default_str(toText(value));
      if constexpr (std::is_enum_v<M>) {
        e.option->check(oneOf(enumChoices<M>()));
      }
    });
  }

  /// \brief Sets every given option whose prefix is `prefix` on `options` and validates the
  /// result (when T has validate()); a malformed or out-of-range value throws
  /// CLI::ValidationError naming the flag (exit code 2).
  template <class T>
  void apply(T& options, const std::string& prefix = "") const {
    for (const Entry& e : entries_) {
      if (e.prefix != prefix || e.option == nullptr || e.option->count() == 0) continue;
      try {
        if (!setFieldText(options, e.path, e.text, e.flag))
          throw CLI::ValidationError(e.flag, "not an option of " + std::string(OptionTable<T>::name));
      } catch (const InvalidArgument& error) {
        throw CLI::ValidationError(e.flag, stripFlag(error.what(), e.flag));
      }
    }
    if constexpr (HasValidateMember<T>::value) {
      try {
        options.validate();
      } catch (const InvalidArgument& error) {
        throw CLI::ValidationError(flagOf(error.what(), prefix), error.what());
      }
    }
  }

  /// \brief The flag of the first option with prefix `prefix` the user gave; "" when none.
  std::string firstGiven(const std::string& prefix) const {
    for (const Entry& e : entries_)
      if (e.prefix == prefix && e.option && e.option->count() > 0) return e.flag;
    return {};
  }

  /// \brief The flag of leaf `path` (with its prefix): "--range-limit" for "rangeLimit".
  std::string flag(const std::string& path, const std::string& prefix = "") const {
    return "--" + kebabCase(prefix + path);
  }

  /// \brief True when the user gave the option of leaf `path` (with its prefix).
  bool given(const std::string& path, const std::string& prefix = "") const {
    for (const Entry& e : entries_)
      if (e.prefix == prefix && e.path == path && e.option && e.option->count() > 0) return true;
    return false;
  }

 private:
  struct Entry {
    std::string prefix;  // "" or "rkhs."
    std::string path;    // camelCase leaf path
    std::string flag;    // --kebab-name
    std::string text;    // the value as given
    CLI::Option* option;
  };

  template <class T, class = void>
  struct HasValidateMember : std::false_type {};
  template <class T>
  struct HasValidateMember<T, std::void_t<decltype(std::declval<const T&>().validate())>>
      : std::true_type {};

  // "--gamma = 'x': expected a number" -> "'x': expected a number" (CLI11 prefixes the flag).
  static std::string stripFlag(const std::string& message, const std::string& flag) {
    const std::string head = flag + " = ";
    return message.rfind(head, 0) == 0 ? message.substr(head.size()) : message;
  }

  // The flag a validate() message names ("SfgmpOptions::maxStep must ..."), for CLI11's
  // "--max-step: ..." prefix; the message itself when no flag matches.
  std::string flagOf(const std::string& message, const std::string& prefix) const {
    const auto colons = message.find("::");
    if (colons != std::string::npos) {
      const auto end = message.find(' ', colons);
      const std::string path = message.substr(colons + 2, end - colons - 2);
      for (const Entry& e : entries_)
        if (e.prefix == prefix && e.path == path) return e.flag;
    }
    return "options";
  }

  std::deque<Entry> entries_;  // deque: CLI11 keeps pointers to `text`
};

}  // namespace sfgmp::cli
