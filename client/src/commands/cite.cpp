// wgclient cite: BibTeX for the paper and for the software (needs no daemon).
#include <iostream>

#include "commands.h"
#include "exit_codes.h"
#include "wetgran/report/citation.h"

namespace wgclient {

Command add_cite(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand(
      "cite", "BibTeX for the paper whose model and analysis this implements, and for the software");
  return {cmd, [](Context& ctx) {
            ctx.out << wetgran::report::paper_bibtex() << "\n" << wetgran::report::software_bibtex();
            return kExitOk;
          }};
}

}  // namespace wgclient
