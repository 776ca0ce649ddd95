#include "wetgran/support/edit_distance.h"

#include <algorithm>
#include <cctype>

namespace wetgran {

std::size_t edit_distance(const std::string& a, const std::string& b) {
  // d[i][j]: distance between the first i characters of a and the first j of b, three rows kept.
  const std::size_t n = b.size();
  std::vector<std::size_t> before(n + 1), prev(n + 1), cur(n + 1);
  for (std::size_t j = 0; j <= n; ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= n; ++j) {
      const std::size_t substitute = prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, substitute});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) cur[j] = std::min(cur[j], before[j - 2] + 1);
    }
    before.swap(prev);
    prev.swap(cur);
  }
  return prev[n];
}

std::optional<std::string> nearest_name(const std::string& word, const std::vector<std::string>& candidates) {
  const auto lower = [](std::string s) {
    for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return s;
  };
  for (const auto& c : candidates)
    if (lower(c) == lower(word)) return c;
  // The word without its leading dashes: "-x" is not one edit from "-q", it shares nothing with it.
  const std::size_t core = word.size() - std::min(word.find_first_not_of('-'), word.size());
  const std::size_t limit = std::max<std::size_t>(1, core / 3);
  std::optional<std::string> best;
  std::size_t best_distance = limit + 1;
  for (const auto& c : candidates) {
    const std::size_t d = edit_distance(word, c);
    if (d < best_distance && d < core) best = c, best_distance = d;
  }
  if (best) return best;
  if (core < 2) return std::nullopt;
  std::optional<std::string> prefixed;
  for (const auto& c : candidates) {
    if (c.rfind(word, 0) != 0 || c == prefixed) continue;
    if (prefixed) return std::nullopt;  // several: the prefix says too little
    prefixed = c;
  }
  return prefixed;
}

std::optional<std::string> unknown_name(const std::string& kind, const std::string& word,
                                        const std::vector<std::string>& candidates) {
  if (auto near = nearest_name(word, candidates))
    return "unknown " + kind + " " + word + "; did you mean " + *near + "?";
  return std::nullopt;
}

}  // namespace wetgran
