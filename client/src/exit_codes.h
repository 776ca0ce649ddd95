// wgclient's exit codes: what a script can rely on (docs/client.md lists them with what is printed).
#pragma once

namespace wgclient {

inline constexpr int kExitOk = 0;           // success
inline constexpr int kExitServerError = 1;  // the server answered with an error, or a waited-for run did not finish ok
inline constexpr int kExitUsage = 2;        // bad command line (unknown option, malformed range, unreadable file)
inline constexpr int kExitUnreachable = 3;  // no answer from the server URL (daemon not running, wrong URL)
inline constexpr int kExitEmpty = 4;        // the answer is empty: no runs match (fit, bands, list)

}  // namespace wgclient
