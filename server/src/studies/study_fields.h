// Reading the members of a study request (docs/api.md, Studies), shared by the kinds of study: each error
// is a 422 naming the field as the request names it ("design.seeds") and what is allowed.
#pragma once

#include <cstdint>
#include <initializer_list>
#include <string>

#include <nlohmann/json.hpp>

#include "wetgran/field_range.h"

namespace wetgran::server {

// The object body[key]; an empty object when it is absent and not required.
const nlohmann::json& study_object_member(const nlohmann::json& body, const char* key, bool required);
// Refuses a member of `object` not in `known`; prefix names the object ("design.", or "" for the body).
void refuse_unknown_members(const nlohmann::json& object, const std::string& prefix,
                            std::initializer_list<const char*> known);
// A number within range.
double study_number_in(const nlohmann::json& v, const std::string& field, const FieldRange& range);
// A non-negative integer up to `max` (a JSON integer parsed from text is unsigned, one built as an int signed).
std::uint64_t study_unsigned_in(const nlohmann::json& v, const std::string& field, std::uint64_t max);
// budget.cpu_seconds (required, in `range`).
double study_budget(const nlohmann::json& body, const FieldRange& range);
// An integer in [lo, hi].
int study_int_in(const nlohmann::json& v, const std::string& field, int lo, int hi);

}  // namespace wetgran::server
