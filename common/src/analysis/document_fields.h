// Fields that several analysis documents hold (the filter applied or echoed, filter.h; the protocol options taken,
// option_sets.h), for the documents' tables (wetgran/support/document.h).
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "wetgran/analysis/filter.h"
#include "wetgran/analysis/option_sets.h"
#include "wetgran/support/document.h"

namespace wetgran::analysis::document_fields {

// "filter": the uniform-shear filter applied, {mode, threshold, profiles} (filter.h).
template <class T>
document::Field<T> filter(FilterOptions T::*member) {
  return document::field("filter", member, "", "the uniform-shear filter applied");
}

// "filter" of the daemon's answers: the filter as the query gave it, {mode, threshold, window} (FilterEcho, the
// Filter component).
template <class T>
document::Field<T> filter_echo(FilterOptions T::*member) {
  return document::custom<T>(
      "filter", "the uniform-shear filter as the query gave it", [] { return document::schema_or_ref<FilterEcho>(); },
      [member](const T& v) { return document::write(FilterEcho{v.*member}); },
      [member](T& v, const nlohmann::json& j, const std::string& path) {
        v.*member = document::read<FilterEcho>(document::detail::object(j, "filter", path),
                                               document::detail::join(path, "filter"));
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
