#pragma once
/// \file names.hpp
/// \brief The closest valid name to a mistyped one, for the "did you mean ...?" of every face
/// (CLI subcommands and options, Python keyword arguments, option values).

#include <string>
#include <vector>

namespace sfgmp {

/// \brief Edit distance between `a` and `b`, case-insensitive, where swapping two adjacent
/// letters counts as one edit (optimal string alignment), so "plna" is 1 from "plan".
int editDistance(const std::string& a, const std::string& b);

/// \brief The candidate closest to `word`, or "" when none is close: within 1 edit for words of
/// up to 3 letters, 2 up to 6, 3 beyond; or a candidate `word` (3 letters or more) begins.
/// Ties go to the first candidate.
std::string closestName(const std::string& word, const std::vector<std::string>& candidates);

/// \brief " (did you mean 'NAME'?)" with `prefix` before NAME ("--" for options), or "" when
/// closestName finds nothing.
std::string didYouMean(const std::string& word, const std::vector<std::string>& candidates,
                       const std::string& prefix = "");

}  // namespace sfgmp
