// Edit distance between two words, and the nearest of a list of names: the "did you mean" of the command
// lines (unknown_arguments.h). Written here because CLI11 has none.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace wetgran::cli {

// Optimal-string-alignment distance: insertions, deletions, substitutions and swaps of two adjacent
// characters cost 1 each ("strian" -> "strain" is 1), case-sensitive.
std::size_t edit_distance(const std::string& a, const std::string& b);

// The name `word` was meant to be: a candidate equal to it but for case; else the nearest candidate within
// max(1, n / 3) edits and fewer than n, n = the length of `word` without leading dashes (the first of
// equals); else the only candidate that starts with `word` (n >= 2); else nullopt.
std::optional<std::string> nearest_name(const std::string& word, const std::vector<std::string>& candidates);

}  // namespace wetgran::cli
