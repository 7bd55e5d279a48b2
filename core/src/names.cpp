/// \file names.cpp
/// \brief Closest-name suggestions.

#include "sfgmp/names.hpp"

#include <algorithm>
#include <cctype>

namespace sfgmp {

namespace {

std::string lower(const std::string& s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

}  // namespace

int editDistance(const std::string& a0, const std::string& b0) {
  const std::string a = lower(a0), b = lower(b0);
  const std::size_t n = a.size(), m = b.size();
  // d[i][j]: distance between the first i letters of a and the first j of b.
  std::vector<std::vector<int>> d(n + 1, std::vector<int>(m + 1, 0));
  for (std::size_t i = 0; i <= n; ++i) d[i][0] = static_cast<int>(i);
  for (std::size_t j = 0; j <= m; ++j) d[0][j] = static_cast<int>(j);
  for (std::size_t i = 1; i <= n; ++i) {
    for (std::size_t j = 1; j <= m; ++j) {
      const int cost = a[i - 1] == b[j - 1] ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  }
  return d[n][m];
}

std::string closestName(const std::string& word, const std::vector<std::string>& candidates) {
  if (word.empty()) return {};
  const int allowed = word.size() <= 3 ? 1 : word.size() <= 6 ? 2 : 3;
  std::string best;
  int bestDistance = allowed + 1;
  for (const std::string& c : candidates) {
    if (c == word) continue;
    int d = editDistance(word, c);
    if (word.size() >= 3 && lower(c).rfind(lower(word), 0) == 0) d = std::min(d, 1);
    if (d < bestDistance) {
      best = c;
      bestDistance = d;
    }
  }
  return best;
}

std::string didYouMean(const std::string& word, const std::vector<std::string>& candidates,
                       const std::string& prefix) {
  const std::string best = closestName(word, candidates);
  return best.empty() ? std::string() : " (did you mean '" + prefix + best + "'?)";
}

}  // namespace sfgmp
