// wgclient health: is the daemon there, and what is it doing (GET /v1/health).
#include <memory>

#include "commands.h"
#include "exit_codes.h"
#include "format.h"

namespace wgclient {

Command add_health(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand("health", "Check that the daemon answers; its version, workers and run counts");
  return {cmd, [](Context& ctx) {
            const auto h = ctx.api.get("/v1/health");
            if (ctx.options.json) {
              ctx.print_json(h);
              return kExitOk;
            }
            std::string counts;
            const auto runs = h.value("runs", nlohmann::json::object());
      for (const auto& [state, n] : runs.items())
              append_item(counts, ", ", cell(n) + " " + state);
            ctx.out << ctx.api.url().text << ": " << h.value("status", std::string("?")) << ", wgserverd "
                    << h.value("version", std::string("?")) << " (engine " << h.value("engine_version", std::string("?"))
                    << "), " << cell(h.value("workers", nlohmann::json())) << " workers ("
                    << h.value("executor", std::string("?")) << "), runs: " << counts << ", up "
                    << duration(h.value("uptime_seconds", nlohmann::json())) << "\n";
            return kExitOk;
          }};
}

}  // namespace wgclient
