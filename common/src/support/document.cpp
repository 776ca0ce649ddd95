#include "wetgran/support/document.h"

#include <limits>

#include "analysis/json_read.h"
#include "wetgran/validation_error.h"

namespace wetgran::document::detail {

namespace jr = analysis::json_read;

std::string join(const std::string& path, const std::string& key) { return jr::join(path, key); }
std::string at(const std::string& path, const std::string& key, std::size_t i) { return jr::at(path, key, i); }

bool has(const Json& parent, const std::string& key, const std::string& path) {
  if (!parent.is_object()) throw ValidationError(path.empty() ? "(document)" : path, "must be an object", "");
  return parent.contains(key);
}

const Json& member(const Json& parent, const std::string& key, const std::string& path) {
  return jr::member(parent, key, path);
}
const Json& object(const Json& parent, const std::string& key, const std::string& path) {
  return jr::object(parent, key, path);
}
const Json& array(const Json& parent, const std::string& key, const std::string& path) {
  return jr::array(parent, key, path);
}

const Json& element_object(const Json& array, std::size_t i, const std::string& where) {
  const Json& v = array[i];
  if (!v.is_object()) throw ValidationError(where, "must be an object, got " + std::string(v.type_name()), "");
  return v;
}

double number(const Json& parent, const std::string& key, const std::string& path, Null null) {
  return null == Null::Never ? jr::number(parent, key, path) : jr::number_or_null(parent, key, path);
}

std::int64_t integer(const Json& parent, const std::string& key, const std::string& path) {
  return jr::integer<std::int64_t>(parent, key, path);
}

std::uint64_t unsigned_integer(const Json& parent, const std::string& key, const std::string& path) {
  const Json& v = jr::member(parent, key, path);
  if (!v.is_number_unsigned())
    throw ValidationError(join(path, key), "must be a non-negative integer, got " + v.dump(), "");
  return v.get<std::uint64_t>();
}

bool boolean(const Json& parent, const std::string& key, const std::string& path) {
  return jr::boolean(parent, key, path);
}

std::string string(const Json& parent, const std::string& key, const std::string& path) {
  return jr::string(parent, key, path);
}

std::string choice(const Json& parent, const std::string& key, const std::string& path,
                   const std::vector<std::string>& words) {
  std::string v = jr::string(parent, key, path);
  for (const auto& w : words)
    if (v == w) return v;
  std::string listed, allowed;
  // Appended piece by piece: GCC 12 warns (-Wrestrict) on chains of std::string operator+.
  for (std::size_t i = 0; i < words.size(); ++i) {
    std::string quoted = "\"";
    quoted += words[i];
    quoted += '"';
    listed += i == 0 ? "" : i + 1 == words.size() ? " or " : ", ";
    listed += quoted;
    allowed += i == 0 ? "" : ", ";
    allowed += quoted;
  }
  std::string message = "must be ";
  message += listed;
  message += ", got \"";
  message += v;
  message += '"';
  throw ValidationError(join(path, key), message, allowed);
}

std::array<double, 2> interval(const Json& parent, const std::string& key, const std::string& path) {
  const Json& a = jr::array(parent, key, path);
  if (a.size() != 2) throw ValidationError(join(path, key), "must be [lo, hi]", "two numbers or nulls");
  std::array<double, 2> out{};
  for (std::size_t i = 0; i < 2; ++i) {
    if (a[i].is_null())
      out[i] = std::numeric_limits<double>::quiet_NaN();
    else if (a[i].is_number())
      out[i] = a[i].get<double>();
    else
      throw ValidationError(at(path, key, i), "must be a number or null, got " + std::string(a[i].type_name()), "");
  }
  return out;
}

std::vector<std::string> strings(const Json& parent, const std::string& key, const std::string& path) {
  return jr::strings(parent, key, path);
}

std::map<std::string, std::string> string_map(const Json& parent, const std::string& key, const std::string& path) {
  const Json& o = jr::object(parent, key, path);
  std::map<std::string, std::string> out;
  for (const auto& [k, v] : o.items()) out[k] = jr::string(o, k, join(path, key));
  return out;
}

std::vector<std::optional<double>> optional_numbers(const Json& parent, const std::string& key, const std::string& path) {
  const Json& a = jr::array(parent, key, path);
  std::vector<std::optional<double>> out;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].is_null())
      out.emplace_back();
    else if (a[i].is_number())
      out.emplace_back(a[i].get<double>());
    else
      throw ValidationError(at(path, key, i), "must be a number or null, got " + std::string(a[i].type_name()), "");
  }
  return out;
}

void expect(const Json& parent, const std::string& key, const std::string& path, const Json& value) {
  if (value.is_null()) {
    const Json& v = jr::member(parent, key, path);
    if (!v.is_null()) throw ValidationError(join(path, key), "must be null, got " + v.dump(), "null");
  } else if (value.is_number_integer())
    jr::expect_integer(parent, key, path, value.get<int>());
  else
    jr::expect_string(parent, key, path, value.get<std::string>());
}

Json number_json(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }

Json nullable(Json schema) {
  schema["type"] = Json::array({schema["type"], "null"});
  return schema;
}

Json describe(Json schema, const std::string& meaning, const std::string& unit) {
  std::string text = meaning;
  if (!unit.empty()) {
    text += text.empty() ? "(" : " (";
    text += unit;
    text += ')';
  }
  if (!text.empty()) schema["description"] = text;
  return schema;
}

Json words_schema(const std::vector<std::string>& words) { return {{"enum", words}}; }

}  // namespace wetgran::document::detail
