// Test support: temp dirs, a real wgserverd child process, a small synchronous Beast HTTP client.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace wgtest {

class TempDir {
 public:
  TempDir();
  ~TempDir();
  const std::filesystem::path& path() const { return path_; }
  std::string file(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

struct Response {
  int status = 0;
  std::map<std::string, std::string> headers;  // lower-case names
  std::string body;
  nlohmann::json json() const;
  std::string header(const std::string& lower_name) const;
};

// One request per connection unless keep-alive is used through Client.
class Client {
 public:
  explicit Client(unsigned short port) : port_(port) {}
  Response request(const std::string& method, const std::string& target, const std::string& body = {},
                   const std::map<std::string, std::string>& headers = {}) const;
  Response get(const std::string& target) const { return request("GET", target); }
  Response post_json(const std::string& target, const nlohmann::json& body,
                     std::map<std::string, std::string> headers = {}) const;
  Response del(const std::string& target, std::map<std::string, std::string> headers = {}) const {
    return request("DELETE", target, {}, headers);
  }
  // Sends raw bytes and returns the raw reply (until the server closes or 2 s pass).
  std::string raw(const std::string& bytes) const;
  unsigned short port() const { return port_; }

 private:
  unsigned short port_;
};

// A wgserverd child process with its own db file in `dir`, listening on a free loopback port.
class Daemon {
 public:
  Daemon(const TempDir& dir, std::vector<std::string> extra_args = {}, std::string db_name = "wetgran.db");
  ~Daemon();
  Daemon(const Daemon&) = delete;
  Daemon& operator=(const Daemon&) = delete;

  // Starts and waits for the port file (throws on failure).
  void start();
  // Starts and waits for the process to exit; returns its exit code (for failure tests).
  int run_to_exit(std::chrono::seconds timeout = std::chrono::seconds(10));
  int terminate(std::chrono::seconds timeout = std::chrono::seconds(20));  // SIGTERM, wait, exit code
  void kill9();
  bool alive();
  unsigned short port() const { return port_; }
  Client client() const { return Client(port_); }
  std::string log() const;  // its stderr so far
  const std::string& db() const { return db_; }

 private:
  void spawn();
  const TempDir& dir_;
  std::vector<std::string> args_;
  std::string db_, log_, port_file_;
  pid_t pid_ = -1;
  unsigned short port_ = 0;
};

// Reads one integer from a store file directly, read-only (-1 when the query gives no row).
long long sql_scalar(const std::string& db, const char* sql);

// Polls f every 20 ms until it returns true or the timeout passes.
bool wait_for(const std::function<bool()>& f, std::chrono::milliseconds timeout);

// A tiny run (well under a second); `strain` lengthens it for running states.
nlohmann::json tiny_run(int seed = 1, double strain = 1.0, double shear_rate = 0.1);

// A tiny cosine run at the point of tiny_run (L 6, time 2, measuring from time 1, 2 snapshots).
nlohmann::json tiny_cosine_run(int seed = 1, double force_amplitude = 0.01);

// Polls GET /v1/runs/{id} until the state is one of `states`; returns the record.
nlohmann::json wait_state(const Client& c, const std::string& id, const std::vector<std::string>& states,
                          std::chrono::milliseconds timeout = std::chrono::seconds(60));

}  // namespace wgtest
