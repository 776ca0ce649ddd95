// Fields that several analysis documents hold (the filter applied, filter.h; the protocol options taken,
// option_sets.h), for the documents' tables (wetgran/support/document.h).
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "wetgran/analysis/filter.h"
#include "wetgran/analysis/option_sets.h"
#include "wetgran/support/document.h"

namespace wetgran::analysis::document_fields {

// "filter": the uniform-shear filter applied (the Filter component of the OpenAPI document).
template <class T>
document::Field<T> filter(FilterOptions T::*member) {
  return document::custom<T>(
      "filter", "the uniform-shear filter applied", [] { return nlohmann::json{{"$ref", "#/components/schemas/Filter"}}; },
      [member](const T& v) { return to_json(v.*member); },
      [member](T& v, const nlohmann::json& j, const std::string& path) {
        v.*member = filter_options_from_json(document::detail::object(j, "filter", path));
      });
}

// "options": the set of protocol options taken and the others (option_sets.h, the OptionChoice component);
// documents written before it existed have none.
template <class T>
document::Field<T> options(OptionChoice T::*member) {
  return document::if_present(
      document::field("options", member, "", "the set of protocol options taken and the others"));
}

}  // namespace wetgran::analysis::document_fields
