// wgclient's exit codes: the shared table (wetgran/exit_codes.h; docs/exit-codes.md, and docs/client.md
// with what is printed for each), the codes wgclient uses brought into its namespace.
#pragma once

#include "wetgran/exit_codes.h"

namespace wgclient {

using wetgran::kExitEmpty;        // the answer is empty: no runs or rows match (fit, bands, critical, universality,
                                  // list, export)
using wetgran::kExitFailed;       // the server answered with an error, or a waited-for run did not finish ok
using wetgran::kExitOk;
using wetgran::kExitUnreachable;  // no answer from the server URL
using wetgran::kExitUsage;        // bad command line (unknown option, malformed range, unreadable file)

}  // namespace wgclient
