#include "range_list.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "errors.h"

namespace wgclient {
namespace {

std::string trim(std::string s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.pop_back();
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.erase(0, 1);
  return s;
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string item;
  std::istringstream in(s);
  while (std::getline(in, item, sep)) out.push_back(trim(item));
  if (!s.empty() && s.back() == sep) out.emplace_back();
  return out;
}

double parse_number(const std::string& s, const std::string& option, const std::string& whole) {
  double v = 0;
  const char* b = s.data();
  const char* e = b + s.size();
  if (!s.empty() && *b == '+') ++b;
  auto [p, ec] = std::from_chars(b, e, v);
  if (s.empty() || ec != std::errc() || p != e || !std::isfinite(v))
    throw UsageError(option + " '" + whole + "': '" + s + "' is not a number (lists: 0.7,0.74; ranges: start:stop:step)");
  return v;
}

// Decimals after the point in a plain decimal ("0.02" -> 2); -1 for exponent notation.
int decimals(const std::string& s) {
  if (s.find_first_of("eE") != std::string::npos) return -1;
  const auto dot = s.find('.');
  return dot == std::string::npos ? 0 : static_cast<int>(s.size() - dot - 1);
}

double round_to(double v, int places) {
  char buf[64];
  if (places >= 0 && places <= 15) std::snprintf(buf, sizeof buf, "%.*f", places, v);
  else std::snprintf(buf, sizeof buf, "%.12g", v);
  return std::strtod(buf, nullptr);
}

void expand_range(const std::vector<std::string>& parts, const std::string& option, const std::string& whole,
                  bool step_optional, std::vector<double>& out) {
  if (parts.size() != 3 && !(step_optional && parts.size() == 2))
    throw UsageError(option + " '" + whole + "': a range is start:stop:step, e.g. 0.6:0.8:0.02");
  const double start = parse_number(parts[0], option, whole);
  const double stop = parse_number(parts[1], option, whole);
  const double step = parts.size() == 3 ? parse_number(parts[2], option, whole) : 1.0;
  if (!(step > 0)) throw UsageError(option + " '" + whole + "': the step must be positive");
  if (stop < start) throw UsageError(option + " '" + whole + "': stop is below start");
  const double count = std::floor((stop - start) / step + 1e-6) + 1;
  if (count > static_cast<double>(kMaxListValues))
    throw UsageError(option + " '" + whole + "': more than " + std::to_string(kMaxListValues) + " values");
  int places = 0;
  for (const auto& p : parts) {
    const int d = decimals(p);
    places = (d < 0 || places < 0) ? -1 : std::max(places, d);
  }
  for (long i = 0; i < static_cast<long>(count); ++i)
    out.push_back(i == 0 ? start : round_to(start + static_cast<double>(i) * step, places));
}

}  // namespace

std::vector<double> parse_number_list(const std::string& text, const std::string& option) {
  std::vector<double> out;
  if (trim(text).empty()) throw UsageError(option + ": empty list");
  for (const auto& item : split(text, ',')) {
    if (item.empty()) throw UsageError(option + " '" + text + "': empty item in the list");
    const auto parts = split(item, ':');
    if (parts.size() == 1) out.push_back(parse_number(item, option, text));
    else expand_range(parts, option, text, false, out);
    if (out.size() > kMaxListValues)
      throw UsageError(option + " '" + text + "': more than " + std::to_string(kMaxListValues) + " values");
  }
  return out;
}

nlohmann::json parse_value_list(const std::string& text, const std::string& option,
                                const std::vector<std::string>& words) {
  nlohmann::json out = nlohmann::json::array();
  if (trim(text).empty()) throw UsageError(option + ": empty list");
  for (const auto& item : split(text, ',')) {
    if (item.empty()) throw UsageError(option + " '" + text + "': empty item in the list");
    if (std::find(words.begin(), words.end(), item) != words.end()) out.push_back(item);
    else for (double v : parse_number_list(item, option)) out.push_back(v);
    if (out.size() > kMaxListValues)
      throw UsageError(option + " '" + text + "': more than " + std::to_string(kMaxListValues) + " values");
  }
  return out;
}

nlohmann::json parse_seeds(const std::string& text) {
  const std::string option = "--seeds";
  std::vector<double> values;
  bool single = false;
  const auto items = split(text, ',');
  if (trim(text).empty()) throw UsageError("--seeds: empty");
  for (const auto& item : items) {
    if (item.empty()) throw UsageError(option + " '" + text + "': empty item in the list");
    const auto parts = split(item, ':');
    if (parts.size() == 1) values.push_back(parse_number(item, option, text));
    else expand_range(parts, option, text, true, values);
  }
  single = items.size() == 1 && split(items[0], ':').size() == 1;
  nlohmann::json list = nlohmann::json::array();
  for (double v : values) {
    if (v < 0 || v != std::floor(v) || v > 9007199254740992.0)
      throw UsageError(option + " '" + text + "': seeds are non-negative integers");
    list.push_back(static_cast<std::uint64_t>(v));
  }
  if (single) {
    if (values[0] < 1) throw UsageError(option + " '" + text + "': a count of seeds is at least 1 (or give a list: 0,1)");
    return list[0];
  }
  return list;
}

}  // namespace wgclient
