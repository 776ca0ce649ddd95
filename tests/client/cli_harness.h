// Test harness: a temp directory, a wgserverd child process on a free loopback port, and wgclient
// run as a child process with captured stdout, stderr and exit code.
#pragma once

#include <sys/types.h>

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace wgtest {

class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  std::string file(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

class Daemon {
 public:
  // Starts wgserverd (--workers 2 unless extra_args set them) and waits until it listens.
  explicit Daemon(const TempDir& dir, std::vector<std::string> extra_args = {});
  ~Daemon() { stop(); }
  void stop();  // SIGTERM, then SIGKILL after 10 s
  Daemon(const Daemon&) = delete;
  Daemon& operator=(const Daemon&) = delete;
  std::string url() const { return "http://127.0.0.1:" + std::to_string(port_); }
  std::string log() const;

 private:
  pid_t pid_ = -1;
  unsigned short port_ = 0;
  std::string log_;
};

struct CliResult {
  int code = -1;
  std::string out, err;
  nlohmann::json json() const;  // stdout parsed (throws when it is not JSON)
  std::string all() const { return "exit " + std::to_string(code) + "\n--- stdout\n" + out + "--- stderr\n" + err; }
};

// Runs wgclient with `args`; the environment is the test's without WETGRAN_SERVER/WETGRAN_TOKEN, plus `env`.
// stdout_terminal: stdout is a pseudo-terminal (as in an interactive shell) instead of a pipe.
CliResult run_cli(const std::vector<std::string>& args, const std::map<std::string, std::string>& env = {},
                  int timeout_seconds = 60, bool stdout_terminal = false);

// A loopback port on which nothing listens (bound, then closed).
unsigned short closed_port();

// A tiny run (well under a second): phi 0.7, eps 0.05, L 8, strain 1, 5 snapshots.
std::vector<std::string> tiny_run_args(double shear_rate = 0.1, int seed = 1);

// Small text and argument helpers of the CLI tests.
inline bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }
inline std::vector<std::string> cat(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}
inline std::string trim(std::string s) {  // trailing newlines and blanks
  while (!s.empty() && (s.back() == '\n' || s.back() == '\r' || s.back() == ' ')) s.pop_back();
  return s;
}

// Minimal RFC 4180 reader for checking wgclient's CSV (quoted fields, doubled quotes, CRLF or LF).
std::vector<std::vector<std::string>> parse_csv(const std::string& text);

}  // namespace wgtest
