// The point options of the analysis commands (critical, universality, yield): --phi, --eps, --L as the
// run-parameter table describes and bounds them, and the reading of the daemon's document, whose failure is
// the daemon's fault (a message naming the route and the field).
#pragma once

#include <optional>
#include <stdexcept>
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "wetgran/validation_error.h"

namespace wgclient {

// --name with the parameter's meaning and allowed range; `required` makes CLI11 refuse the command without it.
CLI::Option* add_point_option(CLI::App& cmd, const char* name, std::optional<double>& value, bool required = false);

template <class T, class Read>
T read_document(const nlohmann::json& doc, const char* route, const char* what, Read read) {
  try {
    return read(doc);
  } catch (const wetgran::ValidationError& e) {
    throw std::runtime_error(std::string("the daemon's answer to GET ") + route + " is not " + what + ": " + e.what());
  }
}

}  // namespace wgclient
