// CPU time in seconds (user + system): of the calling thread, and of a child process as wait4 reports it.
// The engine times its runs with the thread clock of the calling thread plus those of the run's own worker
// threads (engine/block_team.h; other threads of the daemon or of a test do not count); the daemon charges a
// worker process with its rusage.
#pragma once

#include <sys/resource.h>

namespace wetgran::support {

// CLOCK_THREAD_CPUTIME_ID, s.
double thread_cpu_seconds();
// ru_utime + ru_stime, s.
double cpu_seconds(const rusage& usage);

}  // namespace wetgran::support
