// A document that leaves the analysis (a critical force, a universality fit, ...) described once: a table of
// fields per struct, each with its JSON name, the member it holds, its unit and its meaning. From the table
// come the document's JSON writer (write), its reader (read: errors name the JSON path of the field, e.g.
// "points[3].F_c: must be a number or null") and its JSON Schema (json_schema, the OpenAPI component).
//
// A struct T has a table when a function `const document::Table<T>& document_table(document::Tag<T>)` is
// declared in T's namespace (found by argument-dependent lookup); members that are such structs, vectors of
// them or optionals of them (null when empty) are nested documents.
//
// Numbers: a double is written as null when it is not finite. Null::Never reads only a number back (a
// field that is always defined); Null::Allowed reads null back as NaN. An std::optional of a double, of an
// integer or of a nested document is written as null when empty (Null::Allowed) or left out (Null::Omit),
// and read back the same way; an std::optional<std::string> is left out when empty; in a
// std::vector<std::optional<double>> an empty element is null.
//
// Builders: field (the member's type says the JSON form), choice (a string of a few words), named (an enum
// written as its word from its names table, wetgran/support/enum_names.h), constant (a schema version, a kind),
// group (an object of T's own members), custom (a form of its own), spread (a nested document's fields written
// into T's own object: an answer around a document); only_if and if_present make a field conditional;
// write_fields writes some fields only (a document put together from parts). The JSON is an nlohmann::json
// object, so its keys are written sorted whatever the table's order; the table's order is the reading order
// (only_if may test a field read before).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <iterator>
#include <map>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "wetgran/support/enum_names.h"

namespace wetgran::document {

using Json = nlohmann::json;

template <class T>
struct Tag {};

// Whether a field may be null (Allowed), must hold a value (Never), or is left out when it has none (Omit).
enum class Null { Never, Allowed, Omit };

// One field of a document as the docs list it: "ramps[].F_c" for the field F_c of the elements of ramps.
struct FieldInfo {
  std::string path, unit, meaning;
};

template <class T>
struct Field {
  std::string name;
  std::string unit;  // units.h names; empty for a dimensionless number, a name or a nested document
  std::string meaning;
  Null null = Null::Never;
  std::function<Json()> schema;                               // the value's JSON Schema, without description
  std::function<std::optional<Json>(const T&)> write;         // empty: the field is left out
  std::function<void(T&, const Json& parent, const std::string& path)> read;  // parent: the document object
  std::function<std::vector<FieldInfo>()> children;  // the fields of a nested document written inline
  bool always = true;  // written in every document (the schema requires it); false: see only_if, if_present
  bool spread = false;  // its JSON is an object whose fields are written into the document's own (see spread)
};

template <class T>
struct Table {
  std::string component;    // the OpenAPI component name (nested fields refer to it); empty: written inline
  std::string description;  // one line
  std::vector<Field<T>> fields;
};

template <class T>
concept Documented = requires { document_table(Tag<T>{}); };

template <class T>
const Table<T>& table_of() {
  return document_table(Tag<T>{});
}

// The reading primitives: errors name join(path, key) and what was expected.
namespace detail {
std::string join(const std::string& path, const std::string& key);
std::string at(const std::string& path, const std::string& key, std::size_t i);
bool has(const Json& parent, const std::string& key, const std::string& path);  // throws unless an object
const Json& member(const Json& parent, const std::string& key, const std::string& path);
const Json& object(const Json& parent, const std::string& key, const std::string& path);
const Json& array(const Json& parent, const std::string& key, const std::string& path);
const Json& element_object(const Json& array, std::size_t i, const std::string& where);
double number(const Json& parent, const std::string& key, const std::string& path, Null null);
std::int64_t integer(const Json& parent, const std::string& key, const std::string& path);
std::uint64_t unsigned_integer(const Json& parent, const std::string& key, const std::string& path);
bool boolean(const Json& parent, const std::string& key, const std::string& path);
std::string string(const Json& parent, const std::string& key, const std::string& path);
std::string choice(const Json& parent, const std::string& key, const std::string& path,
                   const std::vector<std::string>& words);
std::array<double, 2> interval(const Json& parent, const std::string& key, const std::string& path);
std::vector<std::string> strings(const Json& parent, const std::string& key, const std::string& path);
std::map<std::string, std::string> string_map(const Json& parent, const std::string& key, const std::string& path);
std::vector<std::optional<double>> optional_numbers(const Json& parent, const std::string& key, const std::string& path);
void expect(const Json& parent, const std::string& key, const std::string& path, const Json& value);
Json number_json(double v);  // null when not finite
Json nullable(Json schema);  // {"type": [t, "null"]}
Json describe(Json schema, const std::string& meaning, const std::string& unit);
Json words_schema(const std::vector<std::string>& words);
template <class>
inline constexpr bool kAlwaysFalse = false;
template <class M>
struct IsOptional : std::false_type {};
template <class E>
struct IsOptional<std::optional<E>> : std::true_type {
  using Element = E;
};
template <class M>
inline constexpr bool kIsOptionalInteger = false;
template <class E>
inline constexpr bool kIsOptionalInteger<std::optional<E>> = std::is_integral_v<E> && !std::is_same_v<E, bool>;
template <class M>
struct IsVector : std::false_type {};
template <class E>
struct IsVector<std::vector<E>> : std::true_type {
  using Element = E;
};
}  // namespace detail

template <Documented T>
Json write(const T& value);
template <Documented T>
T read(const Json& j, const std::string& path = "");
template <Documented T>
Json json_schema();
template <Documented T>
std::vector<FieldInfo> field_list();

namespace detail {
// The fields of U except those named in `skip`, read from the object `j`.
template <Documented U>
void read_fields(U& value, const Json& j, const std::string& path, const std::vector<std::string>& skip);
}  // namespace detail

// The fields of a nested document U under `prefix`, or none when U is a component of its own.
template <Documented U>
std::vector<FieldInfo> nested_fields(const std::string& prefix) {
  std::vector<FieldInfo> out;
  if (!table_of<U>().component.empty()) return out;
  for (auto f : field_list<U>()) {
    f.path = prefix + f.path;
    out.push_back(std::move(f));
  }
  return out;
}

// A nested document's schema: a $ref to its component, or the schema itself.
template <Documented U>
Json schema_or_ref() {
  const Table<U>& t = table_of<U>();
  if (!t.component.empty()) return {{"$ref", "#/components/schemas/" + t.component}};
  return json_schema<U>();
}

// The field `name` held in `member`. The member's type says how it is written, read and described.
template <class T, class M>
Field<T> field(std::string name, M T::*member, std::string unit, std::string meaning, Null null = Null::Never) {
  Field<T> f{std::move(name), std::move(unit), std::move(meaning), null, {}, {}, {}, {}, null != Null::Omit};
  const std::string key = f.name;
  if constexpr (std::is_same_v<M, double>) {
    f.schema = [null] { return null == Null::Never ? Json{{"type", "number"}} : detail::nullable({{"type", "number"}}); };
    f.write = [member](const T& v) -> std::optional<Json> { return detail::number_json(v.*member); };
    f.read = [member, key, null](T& v, const Json& j, const std::string& path) {
      v.*member = detail::number(j, key, path, null);
    };
  } else if constexpr (std::is_same_v<M, std::optional<double>>) {
    f.schema = [] { return detail::nullable({{"type", "number"}}); };
    f.write = [member, null](const T& v) -> std::optional<Json> {
      if (!(v.*member)) return null == Null::Omit ? std::nullopt : std::optional<Json>(Json(nullptr));
      return detail::number_json(*(v.*member));
    };
    f.read = [member, key, null](T& v, const Json& j, const std::string& path) {
      if (null == Null::Omit && !detail::has(j, key, path)) return;
      if (detail::member(j, key, path).is_null()) return;
      v.*member = detail::number(j, key, path, Null::Never);
    };
  } else if constexpr (detail::kIsOptionalInteger<M>) {
    f.schema = [null] { return null == Null::Omit ? Json{{"type", "integer"}} : detail::nullable({{"type", "integer"}}); };
    f.write = [member, null](const T& v) -> std::optional<Json> {
      if (!(v.*member)) return null == Null::Omit ? std::nullopt : std::optional<Json>(Json(nullptr));
      return Json(*(v.*member));
    };
    f.read = [member, key, null](T& v, const Json& j, const std::string& path) {
      using E = typename M::value_type;
      if (null == Null::Omit && !detail::has(j, key, path)) return;
      if (null != Null::Omit && detail::member(j, key, path).is_null()) return;
      if constexpr (std::is_unsigned_v<E>)
        v.*member = static_cast<E>(detail::unsigned_integer(j, key, path));
      else
        v.*member = static_cast<E>(detail::integer(j, key, path));
    };
  } else if constexpr (std::is_same_v<M, std::vector<std::optional<double>>>) {
    f.schema = [] { return Json{{"type", "array"}, {"items", detail::nullable({{"type", "number"}})}}; };
    f.write = [member](const T& v) -> std::optional<Json> {
      Json out = Json::array();
      for (const auto& x : v.*member) out.push_back(x ? detail::number_json(*x) : Json(nullptr));
      return out;
    };
    f.read = [member, key](T& v, const Json& j, const std::string& path) {
      v.*member = detail::optional_numbers(j, key, path);
    };
  } else if constexpr (std::is_same_v<M, bool>) {
    f.schema = [] { return Json{{"type", "boolean"}}; };
    f.write = [member](const T& v) -> std::optional<Json> { return Json(v.*member); };
    f.read = [member, key](T& v, const Json& j, const std::string& path) { v.*member = detail::boolean(j, key, path); };
  } else if constexpr (std::is_integral_v<M>) {
    f.schema = [] { return Json{{"type", "integer"}}; };
    f.write = [member](const T& v) -> std::optional<Json> { return Json(v.*member); };
    f.read = [member, key](T& v, const Json& j, const std::string& path) {
      if constexpr (std::is_unsigned_v<M>)
        v.*member = static_cast<M>(detail::unsigned_integer(j, key, path));
      else
        v.*member = static_cast<M>(detail::integer(j, key, path));
    };
  } else if constexpr (std::is_same_v<M, std::string>) {
    f.schema = [] { return Json{{"type", "string"}}; };
    f.write = [member](const T& v) -> std::optional<Json> { return Json(v.*member); };
    f.read = [member, key](T& v, const Json& j, const std::string& path) { v.*member = detail::string(j, key, path); };
  } else if constexpr (std::is_same_v<M, std::optional<std::string>>) {
    f.schema = [] { return Json{{"type", "string"}}; };
    f.write = [member](const T& v) -> std::optional<Json> {
      return v.*member ? std::optional<Json>(Json(*(v.*member))) : std::nullopt;
    };
    f.read = [member, key](T& v, const Json& j, const std::string& path) {
      if (detail::has(j, key, path)) v.*member = detail::string(j, key, path);
    };
    f.null = Null::Omit;
    f.always = false;
  } else if constexpr (std::is_same_v<M, std::array<double, 2>>) {
    f.schema = [] {
      return Json{{"type", "array"}, {"minItems", 2}, {"maxItems", 2}, {"items", detail::nullable({{"type", "number"}})}};
    };
    f.write = [member](const T& v) -> std::optional<Json> {
      return Json::array({detail::number_json((v.*member)[0]), detail::number_json((v.*member)[1])});
    };
    f.read = [member, key](T& v, const Json& j, const std::string& path) { v.*member = detail::interval(j, key, path); };
  } else if constexpr (std::is_same_v<M, std::vector<std::string>>) {
    f.schema = [] { return Json{{"type", "array"}, {"items", {{"type", "string"}}}}; };
    f.write = [member](const T& v) -> std::optional<Json> {
      Json out = Json::array();
      for (const auto& s : v.*member) out.push_back(s);
      return out;
    };
    f.read = [member, key](T& v, const Json& j, const std::string& path) { v.*member = detail::strings(j, key, path); };
  } else if constexpr (std::is_same_v<M, std::map<std::string, std::string>>) {
    f.schema = [] { return Json{{"type", "object"}, {"additionalProperties", {{"type", "string"}}}}; };
    f.write = [member](const T& v) -> std::optional<Json> { return Json(v.*member); };
    f.read = [member, key](T& v, const Json& j, const std::string& path) {
      v.*member = detail::string_map(j, key, path);
    };
  } else if constexpr (Documented<M>) {
    f.schema = [] { return schema_or_ref<M>(); };
    f.children = [key] { return nested_fields<M>(key + "."); };
    f.write = [member](const T& v) -> std::optional<Json> { return write(v.*member); };
    f.read = [member, key](T& v, const Json& j, const std::string& path) {
      v.*member = read<M>(detail::object(j, key, path), detail::join(path, key));
    };
  } else if constexpr (detail::IsOptional<M>::value) {
    using E = typename detail::IsOptional<M>::Element;
    static_assert(Documented<E>, "document::field: an optional of a type without a document table");
    f.schema = [null] {
      if (null == Null::Omit) return schema_or_ref<E>();
      return Json{{"oneOf", Json::array({schema_or_ref<E>(), Json{{"type", "null"}}})}};
    };
    f.children = [key] { return nested_fields<E>(key + "."); };
    f.write = [member, null](const T& v) -> std::optional<Json> {
      if (v.*member) return write(*(v.*member));
      return null == Null::Omit ? std::nullopt : std::optional<Json>(Json(nullptr));
    };
    f.read = [member, key, null](T& v, const Json& j, const std::string& path) {
      if (null == Null::Omit && !detail::has(j, key, path)) return;
      if (null != Null::Omit && detail::member(j, key, path).is_null()) return;
      v.*member = read<E>(detail::object(j, key, path), detail::join(path, key));
    };
  } else if constexpr (detail::IsVector<M>::value) {
    using E = typename detail::IsVector<M>::Element;
    static_assert(Documented<E>, "document::field: a vector of a type without a document table");
    f.schema = [] { return Json{{"type", "array"}, {"items", schema_or_ref<E>()}}; };
    f.children = [key] { return nested_fields<E>(key + "[]."); };
    f.write = [member](const T& v) -> std::optional<Json> {
      Json out = Json::array();
      for (const auto& e : v.*member) out.push_back(write(e));
      return out;
    };
    f.read = [member, key](T& v, const Json& j, const std::string& path) {
      const Json& a = detail::array(j, key, path);
      M out;
      for (std::size_t i = 0; i < a.size(); ++i) {
        const std::string where = detail::at(path, key, i);
        out.push_back(read<E>(detail::element_object(a, i, where), where));
      }
      v.*member = std::move(out);
    };
  } else {
    static_assert(detail::kAlwaysFalse<M>, "document::field: no JSON form for this member type");
  }
  return f;
}

// A string field that holds one of `words`.
template <class T>
Field<T> choice(std::string name, std::string T::*member, std::vector<std::string> words, std::string meaning) {
  Field<T> f = field(std::move(name), member, "", std::move(meaning));
  const std::string key = f.name;
  f.schema = [words] { return detail::words_schema(words); };
  f.read = [member, key, words](T& v, const Json& j, const std::string& path) {
    v.*member = detail::choice(j, key, path, words);
  };
  return f;
}

// An enum field written as its word in `names` (enum_names.h); read refuses any other word with an error that
// names the field, the word and the allowed words.
template <class T, class E, std::size_t N>
Field<T> named(std::string name, E T::*member, const EnumNames<E, N>& names, std::string meaning) {
  Field<T> f{std::move(name), "", std::move(meaning), Null::Never, {}, {}, {}, {}, true};
  const std::string key = f.name;
  const std::vector<std::string> words = names.names();
  f.schema = [words] { return detail::words_schema(words); };
  f.write = [member, names](const T& v) -> std::optional<Json> { return Json(names.to_string(v.*member)); };
  f.read = [member, key, words, names](T& v, const Json& j, const std::string& path) {
    v.*member = names.parse(detail::choice(j, key, path, words));
  };
  return f;
}

// A field every document of the kind holds with the same value (a schema version, a kind name); read checks it.
template <class T>
Field<T> constant(std::string name, Json value, std::string meaning) {
  Field<T> f{std::move(name), "", std::move(meaning), Null::Never, {}, {}, {}, {}, true};
  const std::string key = f.name;
  f.schema = [value] { return Json{{"const", value}}; };
  f.write = [value](const T&) -> std::optional<Json> { return value; };
  f.read = [key, value](T&, const Json& j, const std::string& path) { detail::expect(j, key, path, value); };
  return f;
}

// A field whose JSON form is not one of field()'s: its schema, writer and reader given (`read` gets the
// document object holding the field and the document's path).
template <class T>
Field<T> custom(std::string name, std::string meaning, std::function<Json()> schema,
                std::function<Json(const T&)> write,
                std::function<void(T&, const Json& parent, const std::string& path)> read) {
  return {std::move(name),
          "",
          std::move(meaning),
          Null::Never,
          std::move(schema),
          [write](const T& v) -> std::optional<Json> { return write(v); },
          std::move(read),
          {},
          true};
}

// `f` written only when `holds(value)`, and read only when `holds` the value read so far (the fields above it
// in the table): a field that exists exactly when another says so.
template <class T, class Holds>
Field<T> only_if(Field<T> f, Holds holds) {
  auto write = f.write;
  auto read = f.read;
  f.write = [write, holds](const T& v) -> std::optional<Json> { return holds(v) ? write(v) : std::nullopt; };
  f.read = [read, holds](T& v, const Json& j, const std::string& path) {
    if (holds(v)) read(v, j, path);
  };
  f.always = false;
  return f;
}

// `f` read only when its key is there (documents written before the field existed keep the default); written
// only when `written(value)` holds, or always without it.
template <class T>
Field<T> if_present(Field<T> f, std::type_identity_t<std::function<bool(const T&)>> written = {}) {
  auto write = f.write;
  auto read = f.read;
  const std::string key = f.name;
  if (written) f.write = [write, written](const T& v) -> std::optional<Json> { return written(v) ? write(v) : std::nullopt; };
  f.read = [read, key](T& v, const Json& j, const std::string& path) {
    if (detail::has(j, key, path)) read(v, j, path);
  };
  f.always = false;
  return f;
}

// An object `name` whose fields are members of T itself (a group of T's numbers written together).
template <class T>
Field<T> group(std::string name, std::string meaning, std::vector<Field<T>> fields) {
  Field<T> f{std::move(name), "", std::move(meaning), Null::Never, {}, {}, {}, {}, true};
  const std::string key = f.name;
  f.schema = [fields] {
    Json properties = Json::object(), required = Json::array();
    for (const auto& g : fields) {
      properties[g.name] = detail::describe(g.schema(), g.meaning, g.unit);
      if (g.always) required.push_back(g.name);
    }
    return Json{{"type", "object"}, {"properties", properties}, {"required", required}};
  };
  f.write = [fields](const T& v) -> std::optional<Json> {
    Json out = Json::object();
    for (const auto& g : fields)
      if (auto w = g.write(v)) out[g.name] = std::move(*w);
    return out;
  };
  f.read = [fields, key](T& v, const Json& j, const std::string& path) {
    const Json& o = detail::object(j, key, path);
    for (const auto& g : fields) g.read(v, o, detail::join(path, key));
  };
  f.children = [fields, key] {
    std::vector<FieldInfo> out;
    for (const auto& g : fields) out.push_back({key + "." + g.name, g.unit, g.meaning});
    return out;
  };
  return f;
}

// The document U held in `member` with its fields written into T's own object rather than under a key: an
// answer that is a document with fields of its own around it (the point asked for, the filter as the query
// gave it). U's fields named in `own` are T's: they are not written from U, and `fill` gives them to the U
// read (T's fields above this one in the table are read by then). A document holds U exactly when it has U's
// field `key`; without U it holds the fields `otherwise` instead. Its schema is one of the two forms. `name`
// names the piece in the field list only; it is no key of the document.
template <class T, class U>
Field<T> spread(std::string name, std::optional<U> T::*member, std::string key, std::vector<std::string> own,
                std::function<void(const T&, U&)> fill, std::vector<Field<T>> otherwise, std::string meaning) {
  Field<T> f{std::move(name), "", std::move(meaning), Null::Never, {}, {}, {}, {}, false, true};
  const auto is_own = [own](const std::string& n) { return std::find(own.begin(), own.end(), n) != own.end(); };
  f.schema = [key, is_own, otherwise] {
    Json with = json_schema<U>(), required = Json::array();
    for (const auto& n : with["required"])
      if (!is_own(n.get<std::string>())) required.push_back(n);
    with["required"] = std::move(required);
    for (auto it = with["properties"].begin(); it != with["properties"].end();)
      it = is_own(it.key()) ? with["properties"].erase(it) : std::next(it);
    Json properties = Json::object(), needed = Json::array();
    for (const auto& g : otherwise) {
      properties[g.name] = detail::describe(g.schema(), g.meaning, g.unit);
      if (g.always) needed.push_back(g.name);
    }
    Json without = {{"type", "object"},
                    {"properties", properties},
                    {"required", needed},
                    {"not", {{"required", Json::array({key})}}}};
    return Json{{"oneOf", Json::array({with, without})}};
  };
  f.write = [member, is_own, otherwise](const T& v) -> std::optional<Json> {
    Json out = Json::object();
    if (v.*member) {
      Json written = write(*(v.*member));
      for (auto& [k, x] : written.items())
        if (!is_own(k)) out[k] = std::move(x);
    } else {
      for (const auto& g : otherwise)
        if (auto w = g.write(v)) out[g.name] = std::move(*w);
    }
    return out;
  };
  f.read = [member, key, own, fill, otherwise](T& v, const Json& j, const std::string& path) {
    if (!detail::has(j, key, path)) {
      for (const auto& g : otherwise) g.read(v, j, path);
      return;
    }
    U u{};
    detail::read_fields(u, j, path, own);
    fill(v, u);
    v.*member = std::move(u);
  };
  f.children = [is_own, otherwise] {
    std::vector<FieldInfo> out;
    for (auto& i : field_list<U>())
      if (!is_own(i.path.substr(0, i.path.find_first_of(".[")))) out.push_back(std::move(i));
    for (const auto& g : otherwise) out.push_back({g.name, g.unit, g.meaning});
    return out;
  };
  return f;
}

template <Documented T>
Json write(const T& value) {
  Json out = Json::object();
  for (const auto& f : table_of<T>().fields)
    if (auto v = f.write(value)) {
      if (!f.spread) {
        out[f.name] = std::move(*v);
        continue;
      }
      for (auto& [k, x] : v->items()) out[k] = std::move(x);
    }
  return out;
}

// Only the fields `names` of `value`'s document, written into `out`: a document put together in parts (a part
// kept in a cache and a part made fresh for every answer).
template <Documented T>
void write_fields(const T& value, const std::vector<std::string>& names, Json& out) {
  for (const auto& f : table_of<T>().fields)
    if (std::find(names.begin(), names.end(), f.name) != names.end())
      if (auto v = f.write(value)) out[f.name] = std::move(*v);
}

namespace detail {
template <Documented U>
void read_fields(U& value, const Json& j, const std::string& path, const std::vector<std::string>& skip) {
  for (const auto& f : table_of<U>().fields)
    if (std::find(skip.begin(), skip.end(), f.name) == skip.end()) f.read(value, j, path);
}
}  // namespace detail

template <Documented T>
T read(const Json& j, const std::string& path) {
  T value{};
  detail::read_fields(value, j, path, {});
  return value;
}

template <Documented T>
Json json_schema() {
  const Table<T>& t = table_of<T>();
  Json properties = Json::object(), required = Json::array();
  Json spread = Json::object();  // the forms of a spread field (its oneOf)
  for (const auto& f : t.fields) {
    if (f.spread) {
      spread = f.schema();
      continue;
    }
    properties[f.name] = detail::describe(f.schema(), f.meaning, f.unit);
    if (f.always) required.push_back(f.name);
  }
  Json s = {{"type", "object"}, {"properties", properties}, {"required", required}};
  for (auto& [k, v] : spread.items()) s[k] = std::move(v);
  if (!t.description.empty()) s["description"] = t.description;
  return s;
}

template <Documented T>
std::vector<FieldInfo> field_list() {
  std::vector<FieldInfo> out;
  for (const auto& f : table_of<T>().fields) {
    if (!f.spread) out.push_back({f.name, f.unit, f.meaning});
    if (f.children)
      for (auto& c : f.children()) out.push_back(std::move(c));
  }
  return out;
}

}  // namespace wetgran::document
