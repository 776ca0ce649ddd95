#include "commands.h"

namespace wgclient {

std::vector<Command> add_all_commands(CLI::App& app) {
  return {add_submit(app), add_sweep(app),  add_status(app),   add_fetch(app),         add_export(app),
          add_fit(app),    add_bands(app),  add_critical(app), add_universality(app),  add_yield(app),   add_cancel(app),
          add_list(app),   add_retry(app),  add_extend(app),   add_health(app),        add_study(app),
          add_cite(app)};
}

}  // namespace wgclient
