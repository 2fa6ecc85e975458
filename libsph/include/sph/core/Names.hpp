// Names of selectable things: "did you mean" and "valid: a, b, c" for the messages that refuse an unknown one.
#pragma once
#include <string>
#include <vector>

namespace sph {

// Case-insensitive Levenshtein distance.
size_t editDistance(const std::string& a, const std::string& b);
// Closest candidate within an edit distance of max(2, |word|/3), or "" if none is that close.
std::string closestMatch(const std::string& word, const std::vector<std::string>& candidates);
// "a, b, c"
std::string joinNames(const std::vector<std::string>& names);
// A number as a message shows it: the shortest of six significant digits ("0.2", "1e-08").
std::string formatNumber(double v);

} // namespace sph
