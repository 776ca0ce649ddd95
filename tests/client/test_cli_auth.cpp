// --token / WETGRAN_TOKEN: sent as Authorization: Bearer; a 401 explains how to give it.
#include <gtest/gtest.h>

#include <fstream>

#include "cli_harness.h"

using wgtest::run_cli;

TEST(CliAuth, TokenFromOptionOrEnvironment) {
  wgtest::TempDir dir;
  std::ofstream(dir.file("token")) << "s3cret\n";
  wgtest::Daemon d(dir, {"--token-file", dir.file("token"), "--workers", "0"});
  std::vector<std::string> submit = {"--server", d.url(), "submit"};
  const auto tiny = wgtest::tiny_run_args();
  submit.insert(submit.end(), tiny.begin(), tiny.end());

  auto r = run_cli(submit);
  EXPECT_EQ(r.code, 1) << r.all();
  EXPECT_NE(r.err.find("401"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("WETGRAN_TOKEN"), std::string::npos) << r.err;

  r = run_cli(submit, {{"WETGRAN_TOKEN", "s3cret"}});
  EXPECT_EQ(r.code, 0) << r.all();
  auto with_option = submit;
  with_option.insert(with_option.begin(), {"--token", "s3cret"});
  r = run_cli(with_option);
  EXPECT_EQ(r.code, 0) << r.all();
  with_option[1] = "wrong";
  EXPECT_EQ(run_cli(with_option).code, 1);
  // Reading needs no token.
  EXPECT_EQ(run_cli({"--server", d.url(), "list"}).code, 0);
}
