// The exit codes of wgsim, wgserverd and wgclient: one meaning per code across the three programs, so that
// a script driving any of them can tell the cases apart (docs/exit-codes.md lists which program uses which).
#pragma once

namespace wetgran {

inline constexpr int kExitOk = 0;           // success
inline constexpr int kExitFailed = 1;       // the run, the command or the request did not succeed; the message says why
inline constexpr int kExitUsage = 2;        // bad command line or invalid parameter (the message names the field)
inline constexpr int kExitCancelled = 3;    // wgsim: the run was stopped by SIGINT/SIGTERM (its result says so)
inline constexpr int kExitEmpty = 4;        // wgclient: the answer is empty, no runs match (fit, bands, critical,
                                            // universality, list, export)
inline constexpr int kExitUnreachable = 5;  // wgclient: no answer from the server URL (daemon not running, wrong URL)
inline constexpr int kExitStore = 6;        // wgserverd: the store cannot be used (not SQLite, foreign, newer, in use)
inline constexpr int kExitListen = 7;       // wgserverd: cannot listen on the address

}  // namespace wetgran
