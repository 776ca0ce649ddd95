// wgclient's number formats: the project's (wetgran/report/format.h, table.h: value ± error, durations,
// cells, tables) and the two only the client's live views use.
#pragma once

#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "wetgran/report/format.h"
#include "wetgran/report/table.h"

namespace wgclient {

using wetgran::report::append_item;
using wetgran::report::cell;
using wetgran::report::display_width;
using wetgran::report::duration;
using wetgran::report::sig;
using wetgran::report::Table;
using wetgran::report::value_err;
using wetgran::report::with_unit;

// "42%", from a fraction in [0, 1].
std::string percent(double fraction);

// j[key] as a double, if it is a number.
std::optional<double> number_at(const nlohmann::json& j, const char* key);

}  // namespace wgclient
