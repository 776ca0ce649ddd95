// The one table of names of an enum: each value with the word that stands for it in JSON, SQL, files and
// command lines. to_string writes the word; parse reads it back and refuses any other word with an
// UnknownName that names the word and the allowed ones. Each enum defines its table once, next to the enum:
//   inline constexpr auto kProtocolNames = enum_names<Protocol>("protocol", {{Protocol::Shear, "shear"}, ...});
// Adding a value is one line in that table.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace wetgran {

// A word that names no value of an enum. what(): "unknown <kind> '<value>' (allowed: a, b, c)".
class UnknownName : public std::invalid_argument {
 public:
  UnknownName(std::string_view kind, std::string_view value, std::string allowed)
      : std::invalid_argument("unknown " + std::string(kind) + " '" + std::string(value) + "' (allowed: " + allowed +
                              ")"),
        value_(value),
        allowed_(std::move(allowed)) {}
  const std::string& value() const { return value_; }
  const std::string& allowed() const { return allowed_; }  // "a, b, c"

 private:
  std::string value_, allowed_;
};

template <class E>
struct EnumName {
  E value;
  const char* name;  // a string literal: to_string hands it out as a C string
};

template <class E, std::size_t N>
class EnumNames {
 public:
  constexpr EnumNames(std::string_view kind, const std::array<EnumName<E>, N>& entries)
      : kind_(kind), entries_(entries) {}

  std::string_view kind() const { return kind_; }  // what the values are ("run state", "protocol")
  constexpr const std::array<EnumName<E>, N>& entries() const { return entries_; }

  // The value's word; every value of the enum is in the table (a test checks it per enum).
  constexpr const char* to_string(E value) const {
    for (const auto& e : entries_)
      if (e.value == value) return e.name;
    return "?";
  }
  constexpr std::optional<E> find(std::string_view name) const {
    for (const auto& e : entries_)
      if (std::string_view(e.name) == name) return e.value;
    return std::nullopt;
  }
  // The value the word stands for; throws UnknownName for any other word.
  E parse(std::string_view name) const {
    if (auto v = find(name)) return *v;
    throw UnknownName(kind_, name, allowed());
  }
  std::vector<std::string> names() const {
    std::vector<std::string> out;
    for (const auto& e : entries_) out.emplace_back(e.name);
    return out;
  }
  std::array<E, N> values() const {
    std::array<E, N> out{};
    for (std::size_t i = 0; i < N; ++i) out[i] = entries_[i].value;
    return out;
  }
  // The words separated by ", " in table order: the allowed range of an error message.
  std::string allowed() const {
    std::string out;
    for (const auto& e : entries_) {
      if (!out.empty()) out += ", ";
      out += e.name;
    }
    return out;
  }

 private:
  std::string_view kind_;
  std::array<EnumName<E>, N> entries_;
};

// The table of E's names: enum_names<E>("kind", {{E::A, "a"}, {E::B, "b"}}) (N follows from the list).
template <class E, std::size_t N>
constexpr EnumNames<E, N> enum_names(std::string_view kind, const EnumName<E> (&entries)[N]) {
  std::array<EnumName<E>, N> a{};
  for (std::size_t i = 0; i < N; ++i) a[i] = entries[i];
  return EnumNames<E, N>(kind, a);
}

}  // namespace wetgran
