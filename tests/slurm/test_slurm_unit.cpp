// The Slurm executor's pure helpers: cost model and time limit, parsing of squeue / scontrol / sacct -c
// output as Slurm 22.05 prints it, Slurm state -> run phase, the stages of a tracked run, the batch script, failure reasons.
#include <gtest/gtest.h>

#include <cmath>

#include <nlohmann/json.hpp>

#include "exec/slurm_executor.h"
#include "exec/slurm_task_script.h"
#include "exec/subprocess.h"
#include "wetgran/run/run_cost.h"

using namespace wetgran;
using namespace wetgran::server;

TEST(SlurmCost, IsTheCostModelsCpuSeconds) {
  RunSpec s;  // phi 0.78, L 20, strain 10, shear rate 0.02, C 1e4
  EXPECT_EQ(slurm::estimated_seconds(s), estimate_cost(s).cpu_seconds);
  EXPECT_GT(slurm::estimated_seconds(s), 1.0);
}

TEST(SlurmCpus, OnePerThreadAndAtLeastTheConfigured) {
  RunSpec s;
  EXPECT_EQ(slurm::cpus_per_task(s, 1), 1);
  EXPECT_EQ(slurm::cpus_per_task(s, 4), 4);
  s.threads = 3;
  EXPECT_EQ(slurm::cpus_per_task(s, 1), 3);
  EXPECT_EQ(slurm::cpus_per_task(s, 2), 3);
  EXPECT_EQ(slurm::cpus_per_task(s, 8), 8);
}

TEST(SlurmCost, HarderDisksNeedSmallerStepsAndMoreTime) {
  RunSpec soft, hard;
  hard.C = 1e5;
  EXPECT_GT(slurm::estimated_seconds(hard), 2 * slurm::estimated_seconds(soft));
}

TEST(SlurmCost, ExplicitDtIsUsed) {
  RunSpec s;
  s.dt = 2.6e-3;
  RunSpec a;
  EXPECT_LT(slurm::estimated_seconds(s), slurm::estimated_seconds(a));
}

// A cosine run's length is its time in tau (RunSpec::strain holds it): its steps are time / dt, as those of an
// unsheared run of that many strain units, and twice the time is twice the steps.
TEST(SlurmCost, ACosineRunCostsItsTime) {
  const auto cosine = [](double time) {
    return run_spec_from_json({{"protocol", "cosine"}, {"phi", 0.7}, {"eps", 0.05}, {"L", 20},
                               {"force_amplitude", 0.01}, {"time", time}, {"time_skip", 0}});
  };
  const RunSpec c = cosine(500);
  RunSpec unsheared = run_spec_from_json({{"phi", 0.7}, {"eps", 0.05}, {"shear_rate", 0}, {"L", 20}, {"strain", 500},
                                          {"strain_skip", 0}});
  EXPECT_EQ(estimate_cost(c).steps, std::ceil(500 / resolved_time_step(c) - 1e-9));
  EXPECT_EQ(estimate_cost(c).steps, estimate_cost(unsheared).steps);
  EXPECT_NEAR(estimate_cost(cosine(1000)).steps, 2 * estimate_cost(c).steps, 1);  // each rounded up to whole steps
  EXPECT_EQ(slurm::estimated_seconds(c), estimate_cost(c).cpu_seconds);
  EXPECT_GT(slurm::time_limit_minutes(slurm::estimated_seconds(cosine(1e5)), 3),
            slurm::time_limit_minutes(slurm::estimated_seconds(c), 3));
}

TEST(SlurmTimeLimit, MarginPlusTwoMinutesRoundedUp) {
  EXPECT_EQ(slurm::time_limit_minutes(0, 3), 2);
  EXPECT_EQ(slurm::time_limit_minutes(60, 3), 5);    // 180 + 120 s
  EXPECT_EQ(slurm::time_limit_minutes(61, 3), 6);    // 303 s -> 6 min
  EXPECT_EQ(slurm::time_limit_minutes(3600, 1.5), 92);
}

TEST(SlurmStates, PhasesOfSlurmWords) {
  using P = slurm::Phase;
  EXPECT_EQ(slurm::phase_of("PENDING"), P::Pending);
  EXPECT_EQ(slurm::phase_of("RUNNING"), P::Running);
  EXPECT_EQ(slurm::phase_of("COMPLETING"), P::Running);
  EXPECT_EQ(slurm::phase_of("COMPLETED"), P::Completed);
  EXPECT_EQ(slurm::phase_of("CANCELLED+"), P::Cancelled);
  EXPECT_EQ(slurm::phase_of("CANCELLED by 0"), P::Cancelled);
  for (const char* s : {"FAILED", "TIMEOUT", "NODE_FAIL", "OUT_OF_MEMORY", "PREEMPTED", "BOOT_FAIL", "DEADLINE"})
    EXPECT_EQ(slurm::phase_of(s), P::Failed) << s;
  EXPECT_EQ(slurm::phase_of("WEIRD"), P::Unknown);
  EXPECT_FALSE(slurm::is_final(P::Running));
  EXPECT_TRUE(slurm::is_final(P::Cancelled));
}

TEST(SlurmStates, EveryWordOfTheTableHasAPhaseAndOtherWordsNone) {
  for (const auto& e : slurm::kJobStateNames.entries()) {
    EXPECT_NE(slurm::phase_of(e.name), slurm::Phase::Unknown) << e.name;
    EXPECT_EQ(slurm::job_state(std::string(e.name) + "+"), e.value) << e.name;
  }
  EXPECT_FALSE(slurm::job_state("WEIRD"));
  EXPECT_FALSE(slurm::job_state(""));
  EXPECT_EQ(slurm::job_state("CANCELLED by 0"), slurm::JobState::Cancelled);
}

TEST(SlurmStages, TransitionsOfATrackedRun) {
  using S = slurm::Stage;
  using E = slurm::StageEvent;
  // Submitted once sbatch accepts it; submitted again (waiting) after a resubmittable end.
  EXPECT_EQ(slurm::next_stage(S::Waiting, E::Accepted), S::Submitted);
  EXPECT_EQ(slurm::next_stage(S::Submitted, E::Ended), S::Waiting);
  EXPECT_EQ(slurm::next_stage(S::ResultOnly, E::Ended), S::Waiting);
  // A cancel: scancel for a task Slurm has, at once for a run it has none of; once only.
  EXPECT_EQ(slurm::next_stage(S::Submitted, E::Cancel), S::Cancelling);
  EXPECT_EQ(slurm::next_stage(S::Waiting, E::Cancel), S::Cancelled);
  EXPECT_EQ(slurm::next_stage(S::ResultOnly, E::Cancel), S::Cancelled);
  EXPECT_FALSE(slurm::next_stage(S::Cancelling, E::Cancel));
  EXPECT_FALSE(slurm::next_stage(S::Cancelled, E::Cancel));
  // A run being cancelled is not submitted again, nor is a submitted one accepted twice.
  EXPECT_FALSE(slurm::next_stage(S::Cancelling, E::Ended));
  EXPECT_FALSE(slurm::next_stage(S::Waiting, E::Ended));
  for (S s : {S::Submitted, S::ResultOnly, S::Cancelling, S::Cancelled}) EXPECT_FALSE(slurm::next_stage(s, E::Accepted));
}

TEST(SlurmScript, ATaskRunsTheWgsimOfItsLineWithQuotedPaths) {
  const std::string script = slurm::task_script("/spool/batches/b1/runs.list", "/spool/it's/runs", "/opt/wg sim");
  EXPECT_EQ(script.rfind("#!/bin/bash\n", 0), 0u) << script;
  EXPECT_NE(script.find("sed -n \"$((SLURM_ARRAY_TASK_ID + 1))p\" '/spool/batches/b1/runs.list'"), std::string::npos)
      << script;
  EXPECT_NE(script.find("cd '/spool/it'\\''s/runs'/\"$run\" || exit 97"), std::string::npos) << script;
  EXPECT_NE(script.find("exec '/opt/wg sim' \"${args[@]}\" 2> worker.log\n"), std::string::npos) << script;
  EXPECT_EQ(script.find('@'), script.find("@]"));  // no placeholder left
}

TEST(SlurmStates, TimeLimitPreemptionAndNodeLossAreSubmittedAgain) {
  for (const char* st : {"TIMEOUT", "PREEMPTED", "NODE_FAIL", "NODE_FAIL+"})
    EXPECT_TRUE(slurm::resubmittable(st, true)) << st;
  // Without checkpoints a run stopped at its time limit would start over and meet the same limit.
  EXPECT_FALSE(slurm::resubmittable("TIMEOUT", false));
  EXPECT_TRUE(slurm::resubmittable("PREEMPTED", false));
  for (const char* st : {"COMPLETED", "FAILED", "CANCELLED", "CANCELLED by 0", "OUT_OF_MEMORY", "BOOT_FAIL",
                         "DEADLINE", "RUNNING", "PENDING", ""})
    EXPECT_FALSE(slurm::resubmittable(st, true)) << st;
}

TEST(SlurmParse, SqueueOneLinePerArrayTask) {
  auto v = slurm::parse_squeue("1_2|PENDING|Resources\n1_0|RUNNING|None\n\n");
  ASSERT_EQ(v.size(), 2u);
  EXPECT_EQ(v[0].id, "1_2");
  EXPECT_EQ(v[0].state, "PENDING");
  EXPECT_EQ(v[0].reason, "Resources");
  EXPECT_EQ(v[1].id, "1_0");
}

TEST(SlurmParse, ScontrolArrayTasksAreNamedByArrayAndTask) {
  const std::string text =
      "JobId=2 ArrayJobId=1 ArrayTaskId=0 JobName=wetgran JobState=COMPLETED Reason=None ExitCode=0:0 RunTime=00:00:02\n"
      "JobId=1 ArrayJobId=1 ArrayTaskId=2 JobName=wetgran JobState=FAILED Reason=NonZeroExitCode ExitCode=2:0\n"
      "JobId=7 JobName=x JobState=TIMEOUT Reason=TimeLimit ExitCode=0:15\n";
  auto v = slurm::parse_scontrol(text);
  ASSERT_EQ(v.size(), 3u);
  EXPECT_EQ(v[0].id, "1_0");
  EXPECT_EQ(v[0].state, "COMPLETED");
  EXPECT_EQ(v[1].id, "1_2");
  EXPECT_EQ(v[1].exit_code, "2:0");
  EXPECT_EQ(v[1].reason, "NonZeroExitCode");
  EXPECT_EQ(v[2].id, "7");
}

TEST(SlurmParse, SacctFromTheJobCompletionFileSkipsItsErrors) {
  auto v = slurm::parse_sacct("sacct: error: Unknown type ArrayJobId: 1\n1|FAILED|2:0\n");
  ASSERT_EQ(v.size(), 1u);
  EXPECT_EQ(v[0].id, "1");
  EXPECT_EQ(v[0].state, "FAILED");
  EXPECT_EQ(v[0].exit_code, "2:0");
}

TEST(SlurmReasons, NameTheStateExitCodeAndWorkerMessage) {
  auto r = slurm::failure_reason({"5_1", "TIMEOUT", "TimeLimit", "0:15"}, "");
  EXPECT_NE(r.find("time limit"), std::string::npos) << r;
  EXPECT_NE(r.find("5_1"), std::string::npos) << r;
  r = slurm::failure_reason({"5_2", "FAILED", "NonZeroExitCode", "2:0"}, "wgsim: phi: must be in (0, 0.9]");
  EXPECT_NE(r.find("exit code 2:0"), std::string::npos) << r;
  EXPECT_NE(r.find("wgsim: phi"), std::string::npos) << r;
  r = slurm::failure_reason({"5_3", "NODE_FAIL", "None", "0:0"}, "");
  EXPECT_NE(r.find("node failed"), std::string::npos) << r;
}

TEST(Subprocess, CapturesOutputAndExitCode) {
  auto r = run_command({"sh", "-c", "echo out; echo err >&2; exit 3"});
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_EQ(r.out, "out\n");
  EXPECT_EQ(r.err, "err\n");
  EXPECT_EQ(r.summary(), "exit 3: err");
}

TEST(Subprocess, MissingProgramAndTimeout) {
  EXPECT_EQ(run_command({"/nonexistent/program"}).exit_code, 127);
  auto r = run_command({"sleep", "5"}, std::chrono::milliseconds(200));
  EXPECT_TRUE(r.timed_out);
  EXPECT_FALSE(r.ok());
}
