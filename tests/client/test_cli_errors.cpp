// Exit codes 2 (usage) and 5 (unreachable) and their messages; exit 1 with the server's problem detail.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <thread>

#include "cli_harness.h"
#include "wetgran/run/run_spec.h"

using wgtest::has;
using wgtest::run_cli;

TEST(CliUsage, HelpAndVersionExitZero) {
  auto r = run_cli({"--help"});
  EXPECT_EQ(r.code, 0) << r.all();
  for (const char* c : {"submit", "sweep", "status", "fetch", "fit", "bands", "cancel", "list", "retry"})
    EXPECT_TRUE(has(r.out, c)) << c;
  EXPECT_TRUE(has(r.out, "4 no runs match (fit, bands, critical, universality, yield, list)")) << r.out;  // docs/exit-codes.md
  r = run_cli({"sweep", "--help"});
  EXPECT_EQ(r.code, 0);
  EXPECT_TRUE(has(r.out, "--strain-skip"));
  EXPECT_EQ(run_cli({"--version"}).code, 0);
}

TEST(CliUsage, BadCommandLinesExitTwo) {
  const std::vector<std::vector<std::string>> bad = {
      {},                                                       // no command
      {"frobnicate"},                                           // unknown command
      {"submit", "--eps", "0.05", "--shear-rate", "0.1"},       // --phi missing
      {"submit", "--phi", "x", "--eps", "0.05", "--shear-rate", "0.1"},
      {"submit", "--phi", "0.7", "--eps", "0.05", "--shear-rate", "0.1", "--integrator", "euler"},
      {"sweep", "--phi", "0.8:0.6:0.1", "--eps", "0.05", "--shear-rate", "0.1"},
      {"sweep", "--phi", "0.7", "--eps", "0.05"},               // no shear rate
      {"sweep", "--file", "/nonexistent/sweep.json"},
      {"fetch"},
      {"fetch", "0123456789abcdef", "--format", "xml"},
      {"fit", "--phi", "0.78"},                                 // --eps, --L missing
      {"list", "--state", "sleeping"},
      {"status", "--bogus"},
      {"--server", "https://127.0.0.1:8080", "list"},
      {"--server", "http://127.0.0.1:notaport", "list"},
  };
  for (const auto& args : bad) {
    const auto r = run_cli(args);
    std::string line;
    for (const auto& a : args) line += a + " ";
    EXPECT_EQ(r.code, 2) << line << "\n" << r.all();
    EXPECT_FALSE(r.err.empty()) << line;
  }
}

TEST(CliUsage, UnknownNamesAreReportedFirstWithTheNearestName) {
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"submit", "--phi", "0.7", "--eps", "0.05", "--shear-rat", "0.05"},
       "unknown option --shear-rat; did you mean --shear-rate?"},
      {{"submt"}, "unknown command submt; did you mean submit?"},
      {{"submit", "--phi", "0.7", "--eps", "0.05", "--shear-rate", "0.1", "--strian", "3"},
       "unknown option --strian; did you mean --strain?"},
      {{"sweep", "--phi", "0.7", "--seed", "3"}, "did you mean --seeds?"},
      {{"status", "--watc"}, "did you mean --watch?"},
      {{"fetch", "0123456789abcdef", "--formt", "csv"}, "did you mean --format?"},
      {{"fit", "--phi", "0.7", "--esp", "0.05", "--L", "8"}, "unknown option --esp; did you mean --eps?"},
      {{"bands", "--eps", "0.05", "--L", "8", "--treshold", "0.2"}, "did you mean --threshold?"},
      {{"cancel", "s1", "--jsn"}, "did you mean --json?"},  // a global option after the command
      {{"list", "--stat", "done"}, "did you mean --state?"},
      {{"retry", "0123456789abcdef", "--wiat"}, "did you mean --wait?"},
      {{"health", "--quite"}, "did you mean --quiet?"},
      {{"health", "extra"}, "unexpected argument extra (see wgclient health --help)"},
      {{"frobnicate"}, "unknown command frobnicate (commands: submit, sweep,"},
  };
  for (const auto& [args, expected] : cases) {
    const auto r = run_cli(args);
    EXPECT_EQ(r.code, 2) << args[0] << "\n" << r.all();
    EXPECT_TRUE(has(r.err, expected)) << expected << "\n" << r.err;
    EXPECT_FALSE(has(r.err, "required")) << r.err;
  }
}

TEST(CliUsage, HelpTextsCiteTheRepositorysDocs) {
  for (const char* c : {"submit", "sweep", "status", "fetch", "fit", "bands", "cancel", "list", "retry", "health"}) {
    const auto r = run_cli({c, "--help"});
    EXPECT_EQ(r.code, 0) << c;
    EXPECT_FALSE(has(r.out, "SPEC")) << c << "\n" << r.out;
  }
  EXPECT_TRUE(has(run_cli({"submit", "--help"}).out, "docs/result-format.md"));
}

TEST(CliUnreachable, ExitFiveNamingTheUrlAndHowToStartTheDaemon) {
  const std::string url = "http://127.0.0.1:" + std::to_string(wgtest::closed_port());
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"--server", url, "list"}, {"--server", url, "status"}, {"--server", url, "health"},
        {"--server", url, "submit", "--phi", "0.7", "--eps", "0.05", "--shear-rate", "0.1"}}) {
    const auto r = run_cli(args);
    EXPECT_EQ(r.code, 5) << r.all();
    EXPECT_TRUE(has(r.err, url)) << r.err;
    EXPECT_TRUE(has(r.err, "may not be running")) << r.err;
    EXPECT_TRUE(has(r.err, "wgserverd --db")) << r.err;
  }
}

TEST(CliUnreachable, EnvironmentSetsTheServerAndJsonReportsTheFailure) {
  const std::string url = "http://127.0.0.1:" + std::to_string(wgtest::closed_port());
  const auto r = run_cli({"list", "--json"}, {{"WETGRAN_SERVER", url}});
  EXPECT_EQ(r.code, 5) << r.all();
  const auto j = r.json();
  EXPECT_EQ(j["error"], "unreachable");
  EXPECT_EQ(j["url"], url);
}

TEST(CliUnreachable, DefaultServerIsLocalhost8080) {
  const auto r = run_cli({"fetch", "--help"});
  EXPECT_EQ(r.code, 0);
  const auto h = run_cli({"--help"});
  EXPECT_TRUE(has(h.out, "http://127.0.0.1:8080")) << h.out;
}

TEST(CliUnreachable, DaemonGoneWhileWatchingExitsFive) {
  wgtest::TempDir dir;
  wgtest::Daemon idle(dir, {"--workers", "0"});  // the run stays queued
  std::vector<std::string> submit = {"--server", idle.url(), "submit"};
  const auto tiny = wgtest::tiny_run_args();
  submit.insert(submit.end(), tiny.begin(), tiny.end());
  auto s = run_cli(submit);
  ASSERT_EQ(s.code, 0) << s.all();
  while (!s.out.empty() && s.out.back() == '\n') s.out.pop_back();
  std::thread stopper([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(700));
    idle.stop();
  });
  const auto r = run_cli({"--server", idle.url(), "status", s.out, "--watch", "--interval", "0.1"}, {}, 30);
  stopper.join();
  EXPECT_EQ(r.code, 5) << r.all();
  EXPECT_TRUE(has(r.err, idle.url())) << r.err;
}

// wgclient cite needs no daemon: the paper's entry with its DOI and the software's with this build's engine
// version, both BibTeX that a reference manager reads (balanced braces, one entry each).
TEST(CliCite, PrintsBibtexForThePaperAndTheSoftware) {
  const auto r = run_cli({"--server", "http://127.0.0.1:1", "cite"});
  ASSERT_EQ(r.code, 0) << r.all();
  EXPECT_TRUE(has(r.out, "@article{Rahbari2015ArrestStress,")) << r.out;
  EXPECT_TRUE(has(r.out, "doi     = {10.1103/PhysRevE.91.062201}")) << r.out;
  EXPECT_TRUE(has(r.out, "@software{wetgran,")) << r.out;
  // One version in `version`: the programs' (wgclient --version); the engine's is named as such in the note.
  const auto v = run_cli({"--version"});
  ASSERT_EQ(v.out.rfind("wgclient ", 0), 0u) << v.out;
  const std::string program_version = v.out.substr(9, v.out.find_first_of(" \n", 9) - 9);
  EXPECT_TRUE(has(r.out, "version = {" + program_version + "}")) << r.out;
  EXPECT_TRUE(has(r.out, std::string("engine version ") + wetgran::kEngineVersion + " ")) << r.out;
  EXPECT_TRUE(has(r.out, "author  = {{The wetgran developers}}")) << r.out;
  const auto year = r.out.find("year    = {");
  ASSERT_NE(year, std::string::npos) << r.out;
  const std::string y = r.out.substr(year + 11, 5);
  EXPECT_TRUE(y.size() == 5 && y[4] == '}' && std::all_of(y.begin(), y.begin() + 4, ::isdigit)) << y;
  int depth = 0, entries = 0;
  for (char c : r.out) {
    depth += (c == '{') - (c == '}');
    EXPECT_GE(depth, 0);
    entries += c == '@';
  }
  EXPECT_EQ(depth, 0);
  EXPECT_EQ(entries, 2);
}

// A range error in a value the user did not give says it is the default (strain 1 leaves the default
// strain_skip 4 out of range); the same error in a value given says nothing of a default.
TEST(CliServerErrors, ARangeErrorSaysWhenTheValueIsADefault) {
  wgtest::TempDir dir;
  wgtest::Daemon idle(dir, {"--workers", "0"});
  const std::vector<std::string> run = {"--server", idle.url(), "submit", "--phi", "0.7", "--eps", "0.05",
                                        "--shear-rate", "0.1", "--L", "8", "--strain", "1"};
  auto r = run_cli(run);
  EXPECT_EQ(r.code, 1) << r.all();
  EXPECT_TRUE(has(r.err, "field:   strain_skip (option --strain-skip) (not given: the value is its default")) << r.err;
  auto given = run;
  given.insert(given.end(), {"--strain-skip", "4"});
  r = run_cli(given);
  EXPECT_EQ(r.code, 1) << r.all();
  EXPECT_TRUE(has(r.err, "field:   strain_skip (option --strain-skip)")) << r.err;
  EXPECT_FALSE(has(r.err, "default")) << r.err;
  // The same for a sweep's grid.
  r = run_cli({"--server", idle.url(), "sweep", "--phi", "0.7", "--eps", "0.05", "--shear-rate", "0.1,0.2", "--L", "8",
               "--strain", "1"});
  EXPECT_EQ(r.code, 1) << r.all();
  EXPECT_TRUE(has(r.err, "(not given: the value is its default")) << r.err;
  // A required parameter left out has no default to speak of (the cosine protocol's force_amplitude).
  r = run_cli({"--server", idle.url(), "submit", "--protocol", "cosine", "--phi", "0.7", "--eps", "0.05"});
  EXPECT_EQ(r.code, 1) << r.all();
  EXPECT_TRUE(has(r.err, "field:   force_amplitude (option --force-amplitude) (not given: it has no default; give it)"))
      << r.err;
  EXPECT_FALSE(has(r.err, "the value is its default")) << r.err;
}

// A host name that does not resolve is a typo to fix, not a daemon to start there.
TEST(CliUnreachable, AnUnknownHostIsNotToldToStartADaemon) {
  const auto r = run_cli({"--server", "http://no-such-host.invalid:8080", "list"});
  EXPECT_EQ(r.code, 5) << r.all();
  EXPECT_TRUE(has(r.err, "cannot resolve host")) << r.err;
  EXPECT_TRUE(has(r.err, "does not resolve")) << r.err;
  EXPECT_FALSE(has(r.err, "wgserverd")) << r.err;
  const auto j = run_cli({"--server", "http://no-such-host.invalid:8080", "--json", "list"});
  EXPECT_EQ(j.code, 5) << j.all();
  EXPECT_FALSE(has(j.out, "\"start\"")) << j.out;
}
