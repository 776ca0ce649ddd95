// wgclient: the command-line client of the wetgran daemon (docs/client.md).
#include <iostream>

#include <CLI/CLI.hpp>

#include "commands/commands.h"
#include "error_report.h"
#include "errors.h"
#include "exit_codes.h"
#include "terminal.h"
#include "wetgran/cli/unknown_arguments.h"

#ifndef WETGRAN_VERSION
#define WETGRAN_VERSION "0.0.0"
#endif

int main(int argc, char** argv) {
  using namespace wgclient;
  CLI::App app{"wgclient: drive the wetgran daemon (wgserverd) from a terminal or a script.\n"
               "Exit codes: 0 ok, 1 the server answered with an error (or a waited-for run failed), 2 usage error,\n"
               "4 no runs match (fit, bands, critical, universality, yield, list), 5 server unreachable\n"
               "(docs/exit-codes.md)."};
  app.set_version_flag("--version", "wgclient " WETGRAN_VERSION);
  GlobalOptions g;
  g.server = kDefaultServer;
  double timeout = 60;
  app.add_option("--server", g.server, "daemon URL")->envname("WETGRAN_SERVER")->capture_default_str();
  app.add_option("--token", g.token, "bearer token for requests that change the store")->envname("WETGRAN_TOKEN");
  app.add_flag("--json", g.json, "machine-readable JSON output on stdout");
  app.add_flag("-q,--quiet", g.quiet, "no messages on stderr except errors, no progress bars");
  app.add_option("--timeout", timeout, "seconds to wait for one HTTP answer")
      ->check(CLI::Range(0.1, 86400.0))
      ->capture_default_str();
  app.require_subcommand(1);
  app.fallthrough();  // global options are accepted after the command too
  app.allow_extras();  // unknown arguments are kept (and inherited by the commands) to be reported first
  const std::vector<Command> commands = add_all_commands(app);

  // An unknown option or command is reported before what CLI11 would say ("--shear-rate is required"
  // when --shear-rat was typed), with the nearest valid name.
  const auto unknown = [&]() -> bool {
    const auto message = wetgran::cli::unknown_argument(app, "wgclient");
    if (message) std::cerr << "wgclient: " << *message << "\n";
    return message.has_value();
  };
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() != 0 && unknown()) return kExitUsage;
    const int rc = app.exit(e);
    return rc == 0 ? kExitOk : kExitUsage;
  }
  if (unknown()) return kExitUsage;

  const Command* chosen = nullptr;
  for (const auto& c : commands)
    if (c.app->parsed()) chosen = &c;
  if (!chosen) return kExitUsage;

  try {
    HttpClient http(parse_server_url(g.server), g.token, std::chrono::milliseconds(static_cast<long>(timeout * 1000)));
    Context ctx{Api(std::move(http)), g, std::cout, std::cerr, stdout_is_terminal()};
    return chosen->run(ctx);
  } catch (const UsageError& e) {
    std::cerr << "wgclient: " << e.what() << "\n";
    return kExitUsage;
  } catch (const ServerError& e) {
    print_server_error(std::cerr, e);
    if (g.json) std::cout << server_error_json(e).dump(2) << "\n";
    return kExitFailed;
  } catch (const UnreachableError& e) {
    print_unreachable(std::cerr, e);
    if (g.json) std::cout << unreachable_json(e).dump(2) << "\n";
    return kExitUnreachable;
  } catch (const std::exception& e) {
    std::cerr << "wgclient: unexpected error: " << e.what() << "\n";
    return kExitFailed;
  }
}
