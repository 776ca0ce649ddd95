#include "test_support.h"

#include <gtest/gtest.h>
#include <sqlite3.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

#include <boost/asio/connect.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>

namespace wgtest {

namespace beast = boost::beast;
namespace http = beast::http;
namespace net = boost::asio;
using tcp = net::ip::tcp;

TempDir::TempDir() {
  std::string tmpl = (std::filesystem::temp_directory_path() / "wgserver-test-XXXXXX").string();
  if (!mkdtemp(tmpl.data())) throw std::runtime_error("mkdtemp failed");
  path_ = tmpl;
}

TempDir::~TempDir() {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

nlohmann::json Response::json() const { return nlohmann::json::parse(body); }

std::string Response::header(const std::string& lower_name) const {
  auto it = headers.find(lower_name);
  return it == headers.end() ? std::string() : it->second;
}

namespace {

constexpr std::size_t kMaxRecordedBody = 4u << 20;  // larger answers are not recorded

// With WETGRAN_RECORD_RESPONSES=DIR, every JSON answer the tests receive is written to DIR as one file
// {method, target, status, content_type, body} (tests/server/response_schemas.py validates them against the
// OpenAPI document).
void record_response(const std::string& method, const std::string& target, const Response& r) {
  static const char* dir = std::getenv("WETGRAN_RECORD_RESPONSES");
  if (!dir || !*dir) return;
  const std::string type = r.header("content-type");
  if (type.find("json") == std::string::npos || r.body.size() > kMaxRecordedBody) return;
  nlohmann::json body = nlohmann::json::parse(r.body, nullptr, false);
  if (body.is_discarded()) return;  // a stream of JSON lines, or a truncated answer a test provokes
  static std::atomic<int> count{0};
  const std::string name = std::string(dir) + "/" + std::to_string(getpid()) + "-" + std::to_string(count++) + ".json";
  const nlohmann::json record = {{"method", method}, {"target", target},     {"status", r.status},
                                 {"content_type", type}, {"body", std::move(body)}};
  std::ofstream(name) << record.dump();
}

}  // namespace

Response Client::request(const std::string& method, const std::string& target, const std::string& body,
                         const std::map<std::string, std::string>& headers) const {
  net::io_context ioc;
  beast::tcp_stream stream(ioc);
  stream.expires_after(std::chrono::seconds(30));
  stream.connect(tcp::endpoint(net::ip::make_address("127.0.0.1"), port_));
  http::request<http::string_body> req;
  req.method_string(method);
  req.target(target);
  req.version(11);
  req.set(http::field::host, "127.0.0.1");
  for (const auto& [k, v] : headers) req.set(k, v);
  if (!body.empty() || method == "POST") {
    req.body() = body;
    req.prepare_payload();
  }
  http::write(stream, req);
  beast::flat_buffer buffer;
  http::response_parser<http::string_body> parser;
  parser.body_limit(1u << 30);
  if (method == "HEAD") parser.skip(true);
  http::read(stream, buffer, parser);
  auto& res = parser.get();
  Response out;
  out.status = static_cast<int>(res.result_int());
  for (const auto& f : res) {
    std::string name(f.name_string());
    for (auto& c : name) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    out.headers[name] = std::string(f.value());
  }
  out.body = std::move(res.body());
  beast::error_code ec;
  stream.socket().shutdown(tcp::socket::shutdown_both, ec);
  record_response(method, target, out);
  return out;
}

Response Client::post_json(const std::string& target, const nlohmann::json& body,
                           std::map<std::string, std::string> headers) const {
  headers.emplace("Content-Type", "application/json");
  return request("POST", target, body.dump(), headers);
}

std::string Client::raw(const std::string& bytes) const {
  net::io_context ioc;
  beast::tcp_stream stream(ioc);
  stream.expires_after(std::chrono::seconds(2));
  stream.connect(tcp::endpoint(net::ip::make_address("127.0.0.1"), port_));
  net::write(stream, net::buffer(bytes));
  std::string out;
  char buf[4096];
  for (;;) {
    beast::error_code ec;
    const std::size_t n = stream.read_some(net::buffer(buf), ec);
    out.append(buf, n);
    if (ec) break;
  }
  return out;
}

Daemon::Daemon(const TempDir& dir, std::vector<std::string> extra_args, std::string db_name)
    : dir_(dir), args_(std::move(extra_args)) {
  static std::atomic<int> counter{0};
  const int n = ++counter;
  db_ = dir_.file(db_name);
  log_ = dir_.file("wgserverd-" + std::to_string(n) + ".log");
  port_file_ = dir_.file("port-" + std::to_string(n));
}

Daemon::~Daemon() {
  if (pid_ > 0) {
    ::kill(pid_, SIGKILL);
    int st = 0;
    ::waitpid(pid_, &st, 0);
  }
}

void Daemon::spawn() {
  std::filesystem::remove(port_file_);
  std::vector<std::string> argv = {WGSERVERD_PATH, "--db", db_, "--listen", "127.0.0.1:0", "--port-file", port_file_};
  bool has_workers = false;
  for (const auto& a : args_) has_workers = has_workers || a == "--workers";
  if (!has_workers) argv.insert(argv.end(), {"--workers", "2"});
  argv.insert(argv.end(), args_.begin(), args_.end());
  std::vector<char*> cargv;
  for (auto& a : argv) cargv.push_back(a.data());
  cargv.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    const int fd = ::open(log_.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    if (fd >= 0) {
      ::dup2(fd, STDERR_FILENO);
      ::dup2(fd, STDOUT_FILENO);
    }
    ::execv(cargv[0], cargv.data());
    ::_exit(127);
  }
  pid_ = pid;
}

void Daemon::start() {
  spawn();
  const bool ok = wait_for(
      [&] {
        std::ifstream in(port_file_);
        unsigned p = 0;
        if (in >> p && p > 0) {
          port_ = static_cast<unsigned short>(p);
          return true;
        }
        return !alive();
      },
      std::chrono::seconds(20));
  if (!ok || port_ == 0) throw std::runtime_error("wgserverd did not start; log:\n" + log());
}

int Daemon::run_to_exit(std::chrono::seconds timeout) {
  spawn();
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    int st = 0;
    if (::waitpid(pid_, &st, WNOHANG) == pid_) {
      pid_ = -1;
      return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return -1;
}

int Daemon::terminate(std::chrono::seconds timeout) {
  if (pid_ <= 0) return -1;
  ::kill(pid_, SIGTERM);
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    int st = 0;
    if (::waitpid(pid_, &st, WNOHANG) == pid_) {
      pid_ = -1;
      return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return -1;
}

void Daemon::kill9() {
  if (pid_ <= 0) return;
  ::kill(pid_, SIGKILL);
  int st = 0;
  ::waitpid(pid_, &st, 0);
  pid_ = -1;
}

bool Daemon::alive() {
  if (pid_ <= 0) return false;
  int st = 0;
  if (::waitpid(pid_, &st, WNOHANG) == pid_) {
    pid_ = -1;
    return false;
  }
  return true;
}

std::string Daemon::log() const {
  std::ifstream in(log_);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

bool wait_for(const std::function<bool()>& f, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    if (f()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return f();
}

long long sql_scalar(const std::string& db, const char* sql) {
  sqlite3* h = nullptr;
  EXPECT_EQ(sqlite3_open_v2(db.c_str(), &h, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  sqlite3_stmt* st = nullptr;
  EXPECT_EQ(sqlite3_prepare_v2(h, sql, -1, &st, nullptr), SQLITE_OK) << sqlite3_errmsg(h);
  long long v = -1;
  if (sqlite3_step(st) == SQLITE_ROW) v = sqlite3_column_int64(st, 0);
  sqlite3_finalize(st);
  sqlite3_close(h);
  return v;
}

nlohmann::json tiny_run(int seed, double strain, double shear_rate) {
  return {{"phi", 0.7},    {"eps", 0.05},          {"shear_rate", shear_rate}, {"L", 8},
          {"seed", seed},  {"strain", strain},     {"strain_skip", 0.5},       {"snapshots", 5}};
}

nlohmann::json tiny_cosine_run(int seed, double force_amplitude) {
  return {{"protocol", "cosine"}, {"phi", 0.7},  {"eps", 0.05},     {"L", 6},        {"seed", seed},
          {"force_amplitude", force_amplitude}, {"time", 2}, {"time_skip", 1}, {"snapshots", 2}};
}

nlohmann::json wait_state(const Client& c, const std::string& id, const std::vector<std::string>& states,
                          std::chrono::milliseconds timeout) {
  nlohmann::json last;
  wait_for(
      [&] {
        auto r = c.get("/v1/runs/" + id);
        if (r.status != 200) return false;
        last = r.json();
        for (const auto& s : states)
          if (last["state"] == s) return true;
        return false;
      },
      timeout);
  return last;
}

}  // namespace wgtest
