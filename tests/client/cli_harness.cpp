#include "cli_harness.h"

#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <pty.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

extern char** environ;

namespace wgtest {
namespace {

int wait_exit(pid_t pid, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    int st = 0;
    if (::waitpid(pid, &st, WNOHANG) == pid) return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
    if (std::chrono::steady_clock::now() >= deadline) return -1;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

std::vector<char*> cstrings(std::vector<std::string>& v) {
  std::vector<char*> out;
  for (auto& s : v) out.push_back(s.data());
  out.push_back(nullptr);
  return out;
}

}  // namespace

TempDir::TempDir() {
  std::string tmpl = (std::filesystem::temp_directory_path() / "wgclient-test-XXXXXX").string();
  if (!::mkdtemp(tmpl.data())) throw std::runtime_error("mkdtemp failed");
  path_ = tmpl;
}

TempDir::~TempDir() {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

Daemon::Daemon(const TempDir& dir, std::vector<std::string> extra_args) {
  const std::string port_file = dir.file("port");
  log_ = dir.file("wgserverd.log");
  std::vector<std::string> argv = {WGSERVERD_PATH, "--db",        dir.file("wetgran.db"), "--listen",
                                   "127.0.0.1:0",  "--port-file", port_file,              "--log-level",
                                   "warn"};
  bool workers = false;
  for (const auto& a : extra_args) workers = workers || a == "--workers";
  if (!workers) argv.insert(argv.end(), {"--workers", "2"});
  argv.insert(argv.end(), extra_args.begin(), extra_args.end());
  auto cargv = cstrings(argv);
  pid_ = ::fork();
  if (pid_ < 0) throw std::runtime_error("fork failed");
  if (pid_ == 0) {
    const int fd = ::open(log_.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    if (fd >= 0) ::dup2(fd, STDERR_FILENO), ::dup2(fd, STDOUT_FILENO);
    ::execv(cargv[0], cargv.data());
    ::_exit(127);
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (std::chrono::steady_clock::now() < deadline) {
    std::ifstream in(port_file);
    unsigned p = 0;
    if (in >> p && p > 0) {
      port_ = static_cast<unsigned short>(p);
      return;
    }
    int st = 0;
    if (::waitpid(pid_, &st, WNOHANG) == pid_) {
      pid_ = -1;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  throw std::runtime_error("wgserverd did not start; log:\n" + log());
}

void Daemon::stop() {
  if (pid_ <= 0) return;
  ::kill(pid_, SIGTERM);
  if (wait_exit(pid_, std::chrono::seconds(10)) < 0) {
    ::kill(pid_, SIGKILL);
    wait_exit(pid_, std::chrono::seconds(10));
  }
  pid_ = -1;
}

std::string Daemon::log() const {
  std::ifstream in(log_);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

nlohmann::json CliResult::json() const { return nlohmann::json::parse(out); }

CliResult run_cli(const std::vector<std::string>& args, const std::map<std::string, std::string>& env,
                  int timeout_seconds, bool stdout_terminal) {
  std::vector<std::string> argv = {WGCLIENT_PATH};
  argv.insert(argv.end(), args.begin(), args.end());
  std::vector<std::string> envv;
  for (char** e = environ; *e; ++e) {
    const std::string kv = *e;
    if (kv.rfind("WETGRAN_SERVER=", 0) == 0 || kv.rfind("WETGRAN_TOKEN=", 0) == 0) continue;
    envv.push_back(kv);
  }
  for (const auto& [k, v] : env) envv.push_back(k + "=" + v);
  auto cargv = cstrings(argv);
  auto cenv = cstrings(envv);

  int out_pipe[2], err_pipe[2];
  if (stdout_terminal) {
    // A pseudo-terminal: the child writes to the slave side, the test reads the master side.
    if (::openpty(&out_pipe[0], &out_pipe[1], nullptr, nullptr, nullptr) != 0) throw std::runtime_error("openpty failed");
  } else if (::pipe(out_pipe) != 0) {
    throw std::runtime_error("pipe failed");
  }
  if (::pipe(err_pipe) != 0) throw std::runtime_error("pipe failed");
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    ::dup2(out_pipe[1], STDOUT_FILENO);
    ::dup2(err_pipe[1], STDERR_FILENO);
    const int devnull = ::open("/dev/null", O_RDONLY);
    if (devnull >= 0) ::dup2(devnull, STDIN_FILENO);
    ::close(out_pipe[0]), ::close(out_pipe[1]), ::close(err_pipe[0]), ::close(err_pipe[1]);
    ::execve(cargv[0], cargv.data(), cenv.data());
    ::_exit(127);
  }
  ::close(out_pipe[1]);
  ::close(err_pipe[1]);
  CliResult r;
  pollfd fds[2] = {{out_pipe[0], POLLIN, 0}, {err_pipe[0], POLLIN, 0}};
  std::string* sinks[2] = {&r.out, &r.err};
  int open_fds = 2;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(timeout_seconds);
  while (open_fds > 0 && std::chrono::steady_clock::now() < deadline) {
    if (::poll(fds, 2, 100) <= 0) continue;
    for (int i = 0; i < 2; ++i) {
      if (fds[i].fd < 0 || !(fds[i].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      char buf[8192];
      const ssize_t n = ::read(fds[i].fd, buf, sizeof buf);
      if (n > 0) {
        sinks[i]->append(buf, static_cast<std::size_t>(n));
      } else {
        ::close(fds[i].fd);
        fds[i].fd = -1;
        --open_fds;
      }
    }
  }
  for (auto& f : fds)
    if (f.fd >= 0) ::close(f.fd);
  r.code = wait_exit(pid, std::chrono::seconds(open_fds > 0 ? 0 : 10));
  if (r.code < 0) {
    ::kill(pid, SIGKILL);
    wait_exit(pid, std::chrono::seconds(10));
    r.err += "\n[test harness: wgclient killed after " + std::to_string(timeout_seconds) + " s]";
  }
  return r;
}

unsigned short closed_port() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = 0;
  socklen_t len = sizeof a;
  if (::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 ||
      ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len) != 0)
    throw std::runtime_error("cannot bind a loopback port");
  ::close(fd);
  return ntohs(a.sin_port);
}

std::vector<std::string> tiny_run_args(double shear_rate, int seed) {
  std::ostringstream rate;
  rate << shear_rate;
  return {"--phi",  "0.7", "--eps",           "0.05", "--shear-rate", rate.str(), "--L",
          "8",      "--seed", std::to_string(seed), "--strain", "1", "--strain-skip", "0.5",
          "--snapshots", "5"};
}

std::vector<std::vector<std::string>> parse_csv(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::vector<std::string> row;
  std::string field;
  bool quoted = false, field_started = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (quoted) {
      if (c == '"' && i + 1 < text.size() && text[i + 1] == '"') field += '"', ++i;
      else if (c == '"') quoted = false;
      else field += c;
    } else if (c == '"' && field.empty()) {
      quoted = field_started = true;
    } else if (c == ',') {
      row.push_back(field), field.clear(), field_started = true;
    } else if (c == '\n' || c == '\r') {
      if (c == '\r' && i + 1 < text.size() && text[i + 1] == '\n') ++i;
      row.push_back(field), field.clear();
      rows.push_back(row), row.clear();
      field_started = false;
    } else {
      field += c, field_started = true;
    }
  }
  if (field_started || !field.empty() || !row.empty()) row.push_back(field), rows.push_back(row);
  if (quoted) throw std::runtime_error("unterminated quoted CSV field");
  return rows;
}

}  // namespace wgtest
