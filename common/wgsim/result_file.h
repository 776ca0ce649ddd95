// Reading one result file for `wgsim fit`: the JSON of a path, with errors that name the file.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

// Parses the file; throws std::runtime_error "<path>: cannot open" or "<path>: not JSON: ...".
nlohmann::json read_result_file(const std::string& path);
