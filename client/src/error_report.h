// The messages of the failure exit codes (exit_codes.h): a server's problem detail (title, field,
// allowed range) and an unreachable server (which URL, and how to start the daemon).
#pragma once

#include <ostream>

#include <nlohmann/json.hpp>

#include "errors.h"

namespace wgclient {

void print_server_error(std::ostream& err, const ServerError& e);
void print_unreachable(std::ostream& err, const UnreachableError& e);

// The same as JSON documents, for --json (printed on stdout).
nlohmann::json server_error_json(const ServerError& e);
nlohmann::json unreachable_json(const UnreachableError& e);

// "wgserverd --db wetgran.db --listen HOST:PORT": how to start a daemon at the URL.
std::string start_command(const std::string& url);

}  // namespace wgclient
