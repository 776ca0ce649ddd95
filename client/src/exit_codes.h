// wgclient's exit codes (issue 5): what a script can rely on.
#pragma once

namespace wgclient {

inline constexpr int kExitOk = 0;           // success
inline constexpr int kExitServerError = 1;  // the server answered with an error, or a waited-for run did not finish ok
inline constexpr int kExitUsage = 2;        // bad command line (unknown option, malformed range, unreadable file)
inline constexpr int kExitUnreachable = 3;  // no answer from the server URL (daemon not running, wrong URL)

}  // namespace wgclient
