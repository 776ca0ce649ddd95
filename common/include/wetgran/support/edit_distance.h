// Edit distance between two words, the nearest of a list of names, and the one wording of an unknown name
// with its suggestion: the "did you mean" of the command lines (cli/unknown_arguments.h) and of the daemon's
// request bodies (run_spec_from_json and the other body readers). Written here because CLI11 has none.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace wetgran {

// Optimal-string-alignment distance: insertions, deletions, substitutions and swaps of two adjacent
// characters cost 1 each ("strian" -> "strain" is 1), case-sensitive.
std::size_t edit_distance(const std::string& a, const std::string& b);

// The name `word` was meant to be: a candidate equal to it but for case; else the nearest candidate within
// max(1, n / 3) edits and fewer than n, n = the length of `word` without leading dashes (the first of
// equals); else the only candidate that starts with `word` (n >= 2); else nullopt.
std::optional<std::string> nearest_name(const std::string& word, const std::vector<std::string>& candidates);

// "unknown <kind> <word>; did you mean <nearest>?" when nearest_name finds one, else nullopt.
// unknown_name("option", "--strian", {"--strain"}), unknown_name("field", "strian", {"strain", ...}).
std::optional<std::string> unknown_name(const std::string& kind, const std::string& word,
                                        const std::vector<std::string>& candidates);

}  // namespace wetgran
