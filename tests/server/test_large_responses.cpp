// The pool of large responses through a real daemon (--max-large-responses 1): a client that asks for an
// export of a run's snapshot rows and never reads them holds the pool's one place, so the next export or
// acceptance request is answered 503 "responses-busy" with Retry-After, while other routes are served; once that
// client goes, the place is free again.
#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <optional>
#include <string>
#include <thread>

#include "test_support.h"

using namespace wgtest;

namespace {

// A connection that sends one request and reads nothing (a small receive window, so that a body of a few
// MiB cannot all be written into the socket's buffers).
class StalledReader {
 public:
  StalledReader(unsigned short port, const std::string& target) : fd_(::socket(AF_INET, SOCK_STREAM, 0)) {
    int small = 4096;
    ::setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &small, sizeof small);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(port);
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (::connect(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) throw std::runtime_error("connect");
    const std::string req = "GET " + target + " HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n";
    if (::send(fd_, req.data(), req.size(), 0) != static_cast<ssize_t>(req.size())) throw std::runtime_error("send");
  }
  ~StalledReader() { close(); }
  // The first bytes of the answer (its status line), peeked without reading them; empty after `timeout`.
  std::string peek_status(std::chrono::milliseconds timeout) const {
    pollfd p{fd_, POLLIN, 0};
    if (::poll(&p, 1, static_cast<int>(timeout.count())) != 1) return {};
    char buf[12];
    const ssize_t n = ::recv(fd_, buf, sizeof buf, MSG_PEEK);
    return n > 0 ? std::string(buf, static_cast<std::size_t>(n)) : std::string();
  }
  void close() {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
  }

 private:
  int fd_;
};

}  // namespace

TEST(LargeResponses, AStalledReaderHoldsThePlaceAndTheNextIsAnswered503) {
  TempDir dir;
  Daemon d(dir, {"--max-large-responses", "1"});
  d.start();
  auto c = d.client();
  auto run = tiny_run(1, 10.0, 0.1);
  run["snapshots"] = 16000;  // ~13 MiB of export rows: more than the sockets' buffers take
  run["strain_skip"] = 0;
  auto r = c.post_json("/v1/runs", run);
  ASSERT_EQ(r.status, 202) << r.body;
  const std::string id = r.json()["id"];
  ASSERT_EQ(wait_state(c, id, {"done", "failed"})["state"], "done");
  ASSERT_EQ(c.get("/v1/export?per=run").status, 200);  // read whole: the place is given back

  // The stalled reader's answer has begun (status line sent, the rows waiting for it): it holds the place
  // then. The export just read gives its place back once its session has finished writing, which can come
  // a moment after its client has read the last byte: a reader that came first was answered 503, and tries
  // again.
  std::optional<StalledReader> stalled;
  std::string status;
  for (int attempt = 0; attempt < 50 && status != "HTTP/1.1 200"; ++attempt) {
    if (attempt > 0) std::this_thread::sleep_for(std::chrono::milliseconds(100));
    stalled.emplace(d.port(), "/v1/export?per=snapshot");
    status = stalled->peek_status(std::chrono::seconds(60));
  }
  ASSERT_EQ(status, "HTTP/1.1 200");
  Response busy;
  ASSERT_TRUE(wait_for([&] { return (busy = c.get("/v1/runs/" + id + "/acceptance")).status == 503; },
                       std::chrono::seconds(20)))
      << busy.status << " " << busy.body;
  EXPECT_EQ(busy.header("content-type"), "application/problem+json");
  EXPECT_EQ(busy.header("retry-after"), "2");
  const auto p = busy.json();
  EXPECT_EQ(p["type"], "urn:wetgran:problem:responses-busy");
  EXPECT_EQ(p["status"], 503);
  EXPECT_NE(p["detail"].get<std::string>().find("retry after"), std::string::npos) << p.dump();
  EXPECT_EQ(c.get("/v1/export?per=run").status, 503);
  // Routes that are not built from a decoded result are served meanwhile.
  EXPECT_EQ(c.get("/v1/runs/" + id + "/result").status, 200);
  EXPECT_EQ(c.get("/v1/health").status, 200);

  stalled->close();
  Response again;
  // The stalled answer's producer stops at its next write to the closed socket: under a sanitizer on a
  // loaded machine that can take tens of seconds.
  EXPECT_TRUE(wait_for([&] { return (again = c.get("/v1/export?per=run")).status == 200; },
                       std::chrono::seconds(90)))
      << again.status << " " << again.body;
  EXPECT_EQ(d.terminate(), 0);
}
