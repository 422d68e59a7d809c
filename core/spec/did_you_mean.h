// "did you mean ...?" for misspelt keys and values of a spec.
#pragma once

#include <string>
#include <vector>

namespace vs::spec {

// Optimal string alignment distance: insertions, deletions, substitutions and transpositions
// of adjacent characters each cost 1 ("trails" -> "trials" is 1, not Levenshtein's 2).
int edit_distance(const std::string& a, const std::string& b);

// The candidate closest to `word`, or "" when none is close enough to be a plausible typo:
// distance at most max(1, |word| / 3) (so "controler" -> "controllers" but "x" -> nothing).
// Ties go to the first candidate, so pass candidates in a meaningful order.
std::string did_you_mean(const std::string& word, const std::vector<std::string>& candidates);

}  // namespace vs::spec
