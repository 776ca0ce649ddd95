#include "wetgran/parameters/parameter.h"

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <limits>

#include "wetgran/support/number_text.h"
#include "wetgran/validation_error.h"

namespace wetgran {
namespace {

using support::exact_number;
using support::shown_json;

// -0 and 0 are the same physics: keep one of them, so that the canonical text (and the run id) is one.
double canonical_zero(double v) { return v == 0.0 ? 0.0 : v; }

bool is_word(const std::vector<std::string>& words, const nlohmann::json& v) {
  return v.is_string() && std::find(words.begin(), words.end(), v.get<std::string>()) != words.end();
}

std::string quoted_list(const std::vector<std::string>& words, const char* sep) {
  std::string out;
  for (const auto& w : words) out += (out.empty() ? "" : sep) + ("\"" + w + "\"");
  return out;
}

void add_bounds(nlohmann::json& j, const FieldRange& r, const char* lo_open_key, const char* hi_open_key) {
  j[r.lo_open ? lo_open_key : "minimum"] = r.lo;
  j[r.hi_open ? hi_open_key : "maximum"] = r.hi;
}

}  // namespace

std::string to_string(ParameterType t) {
  switch (t) {
    case ParameterType::Number: return "number";
    case ParameterType::Integer: return "integer";
    case ParameterType::Boolean: return "boolean";
    case ParameterType::Choice: return "string";
  }
  return "?";
}

std::string Parameter::allowed() const {
  if (!allowed_note.empty()) return allowed_note;
  switch (type) {
    case ParameterType::Number: return words.empty() ? range.text() : quoted_list(words, " or ") + " or " + range.text();
    case ParameterType::Integer: return "integer " + range.text();
    case ParameterType::Boolean: return "true, false";
    case ParameterType::Choice: return quoted_list(words, ", ");
  }
  return {};
}

std::string Parameter::cli_flag() const {
  std::string f = "--" + name;
  std::replace(f.begin(), f.end(), '_', '-');
  return f;
}

nlohmann::json Parameter::read(const nlohmann::json& v) const {
  const std::string got = std::string(", got ") + v.type_name();
  switch (type) {
    case ParameterType::Number: {
      if (is_word(words, v)) return v;
      if (!v.is_number())
        throw ValidationError(name, words.empty() ? "must be a number" + got : "must be a number or " + quoted_list(words, " or ") + got,
                              allowed());
      const double d = canonical_zero(v.get<double>());
      if (!range.contains(d)) throw ValidationError(name, "value " + exact_number(d) + " is out of range", allowed());
      return d;
    }
    case ParameterType::Integer: {
      if (!v.is_number_integer()) throw ValidationError(name, "must be an integer" + got, allowed());
      const bool in = v.is_number_unsigned() ? range.contains_integer(v.get<std::uint64_t>())
                                             : range.contains_integer(v.get<std::int64_t>());
      if (!in) throw ValidationError(name, "value " + shown_json(v) + " is out of range", allowed());
      return v;
    }
    case ParameterType::Boolean:
      if (!v.is_boolean()) throw ValidationError(name, "must be a boolean" + got, allowed());
      return v;
    case ParameterType::Choice:
      if (!is_word(words, v)) throw ValidationError(name, "unknown value " + shown_json(v), allowed());
      return v;
  }
  return v;
}

nlohmann::json Parameter::lex(const std::string& text) const {
  const auto not_a = [&](const char* what) {
    return ValidationError(name, "'" + text + "' is not " + what, allowed());
  };
  const char* b = text.data();
  const char* e = b + text.size();
  switch (type) {
    case ParameterType::Number: {
      if (is_word(words, text)) return text;
      if (b != e && *b == '+') ++b;
      double d = 0;
      const auto [end, ec] = std::from_chars(b, e, d);
      if (ec == std::errc::result_out_of_range && end == e) return std::numeric_limits<double>::infinity();
      if (b == e || ec != std::errc() || end != e) throw not_a("a number");
      return d;
    }
    case ParameterType::Integer: {
      if (b != e && *b == '+') ++b;
      if (b != e && *b == '-') {
        std::int64_t i = 0;
        const auto [end, ec] = std::from_chars(b, e, i);
        if (ec == std::errc::result_out_of_range && end == e) return std::numeric_limits<std::int64_t>::min();
        if (ec != std::errc() || end != e) throw not_a("an integer");
        return i;
      }
      std::uint64_t u = 0;
      const auto [end, ec] = std::from_chars(b, e, u);
      if (ec == std::errc::result_out_of_range && end == e) return std::numeric_limits<std::uint64_t>::max();
      if (b == e || ec != std::errc() || end != e) throw not_a("an integer");
      return u;
    }
    case ParameterType::Boolean:
      if (text == "true" || text == "1") return true;
      if (text == "false" || text == "0") return false;
      throw not_a("true or false");
    case ParameterType::Choice: return text;
  }
  return text;
}

nlohmann::json Parameter::take(const nlohmann::json& object) const {
  const auto it = object.find(name);
  if (it != object.end()) return read(*it);
  if (required()) throw ValidationError(name, "is required (there is no default)", allowed());
  return default_value;
}

nlohmann::json Parameter::describe() const {
  nlohmann::json j;
  j["name"] = name;
  j["type"] = to_string(type);
  j["required"] = required();
  if (!required()) j["default"] = default_value;
  j["allowed"] = allowed();
  if (type == ParameterType::Number || type == ParameterType::Integer)
    add_bounds(j, range, "exclusive_minimum", "exclusive_maximum");
  if (!words.empty()) j[type == ParameterType::Choice ? "choices" : "words"] = words;
  j["unit"] = unit;
  j["meaning"] = meaning;
  if (!protocol.empty()) j["protocol"] = protocol;
  return j;
}

nlohmann::json Parameter::json_schema() const {
  nlohmann::json s;
  switch (type) {
    case ParameterType::Number:
    case ParameterType::Integer: {
      nlohmann::json n = {{"type", to_string(type)}};
      add_bounds(n, range, "exclusiveMinimum", "exclusiveMaximum");
      if (words.empty()) {
        s = n;
      } else {
        s["oneOf"] = nlohmann::json::array();
        for (const auto& w : words) s["oneOf"].push_back({{"const", w}});
        s["oneOf"].push_back(n);
      }
      break;
    }
    case ParameterType::Boolean: s = {{"type", "boolean"}}; break;
    case ParameterType::Choice: s = {{"type", "string"}, {"enum", words}}; break;
  }
  s["description"] = meaning + (unit.empty() ? "" : " (" + unit + ")") +
                     (allowed_note.empty() ? "" : "; allowed: " + allowed_note) +
                     (protocol.empty() ? "" : "; protocol " + protocol + " only");
  if (!required()) s["default"] = default_value;
  return s;
}

const Parameter* find_parameter(const std::vector<Parameter>& table, const std::string& name) {
  for (const auto& p : table)
    if (p.name == name) return &p;
  return nullptr;
}

namespace {
std::string value_text(const nlohmann::json& v) {
  if (v.is_number_float()) return format_number(v.get<double>());
  if (v.is_string()) {
    std::string t = "\"";
    t += v.get<std::string>();
    t += '"';
    return t;
  }
  return v.dump();
}
}  // namespace

namespace {
// "cosine stress" as "cosine, stress".
// "(cosine, stress only) " for the protocols "cosine stress"; empty for every protocol.
std::string protocol_tag(const std::string& names) {
  if (names.empty()) return {};
  std::string out = "(";
  for (char c : names) {
    if (c == ' ') out.push_back(',');
    out.push_back(c);
  }
  out.append(" only) ");
  return out;
}
}  // namespace

std::string markdown_table(const std::vector<Parameter>& table) {
  std::string out = "| name | type | default | allowed | unit | meaning |\n| --- | --- | --- | --- | --- | --- |\n";
  for (const auto& p : table) {
    out += "| `" + p.name + "` | " + to_string(p.type) + " | " + (p.required() ? "required" : value_text(p.default_value)) +
           " | " + p.allowed() + " | " + (p.unit.empty() ? "–" : p.unit) + " | " +
           protocol_tag(p.protocol) + p.meaning + " |\n";
  }
  return out;
}

}  // namespace wetgran
