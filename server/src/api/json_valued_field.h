// A field of a daemon answer that holds JSON as it is: a part the daemon keeps as JSON (a study's request,
// the progress its planner stored, a run's parameters) whose shape no table of the answer describes. Its schema
// is given; it is written and read back unchanged (wetgran/support/document.h for the other field kinds).
#pragma once

#include <optional>
#include <string>
#include <utility>

#include "wetgran/support/document.h"

namespace wetgran::server {

// The JSON held in `member`, in every answer.
template <class T>
document::Field<T> json_valued(std::string name, document::Json T::*member, document::Json schema, std::string meaning) {
  const std::string key = name;
  return document::custom<T>(
      std::move(name), std::move(meaning), [schema] { return schema; }, [member](const T& v) { return v.*member; },
      [member, key](T& v, const document::Json& j, const std::string& path) {
        v.*member = document::detail::member(j, key, path);
      });
}

// The JSON held in `member`, left out when it holds none.
template <class T>
document::Field<T> json_valued(std::string name, std::optional<document::Json> T::*member, document::Json schema,
                               std::string meaning) {
  const std::string key = name;
  document::Field<T> f = document::custom<T>(
      std::move(name), std::move(meaning), [schema] { return schema; }, [](const T&) { return document::Json(); },
      [member, key](T& v, const document::Json& j, const std::string& path) {
        if (document::detail::has(j, key, path)) v.*member = document::detail::member(j, key, path);
      });
  f.write = [member](const T& v) -> std::optional<document::Json> { return v.*member; };
  f.null = document::Null::Omit;
  f.always = false;
  return f;
}

}  // namespace wetgran::server
