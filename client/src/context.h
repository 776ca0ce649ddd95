// What every command gets: the API, the global options, the output streams, whether stdout is a
// terminal. Data goes to `out` (stdout), messages to `err` (stderr; silenced by --quiet).
#pragma once

#include <optional>
#include <ostream>
#include <string>

#include <nlohmann/json.hpp>

#include "api.h"

namespace wgclient {

struct GlobalOptions {
  std::string server;                 // --server / WETGRAN_SERVER
  std::optional<std::string> token;   // --token / WETGRAN_TOKEN
  bool json = false;                  // --json: machine-readable output
  bool quiet = false;                 // --quiet: no messages, no progress bars
};

struct Context {
  Api api;
  GlobalOptions options;
  std::ostream& out;
  std::ostream& err;
  bool terminal = false;  // stdout is a terminal: progress bars are drawn

  // Progress bars and live tables only on a terminal, and not with --quiet or --json.
  bool live() const { return terminal && !options.quiet && !options.json; }
  // A message on stderr unless --quiet.
  void info(const std::string& line) const {
    if (!options.quiet) err << line << "\n";
  }
  void print_json(const nlohmann::json& j) const { out << j.dump(2) << "\n"; }
};

}  // namespace wgclient
