// Hostile input at the HTTP and JSON edges: raw HTTP the client library would never send (no Host,
// two Hosts, broken framing), query parameters on every endpoint of the OpenAPI document, messages in
// our own words (byte offsets, no library text), the bearer scheme in any case, the daemon's refusal
// to serve open writes beyond loopback, and its exit code on an address in use.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <sstream>
#include <thread>

#include "api/api.h"
#include "exec/local_executor.h"
#include "api/openapi.h"
#include "exec/run_queue.h"
#include "store/store.h"
#include "test_support.h"

using namespace wgtest;

namespace {

// The problem document of a raw reply ("HTTP/1.1 400 ...\r\n...\r\n\r\n{...}"); null if none.
nlohmann::json raw_problem(const std::string& reply) {
  const auto body = reply.find("\r\n\r\n");
  if (body == std::string::npos) return nullptr;
  return nlohmann::json::parse(reply.substr(body + 4), nullptr, false);
}

int raw_status(const std::string& reply) {
  return reply.size() > 12 && reply.starts_with("HTTP/1.") ? std::stoi(reply.substr(9, 3)) : 0;
}

bool has_library_text(const std::string& body) {
  for (const char* t : {"json.exception", "[json.", "nlohmann", "parse_error", "bad method", "bad field",
                        "bad Content-Length", "multiple Content-Length", "bad obs-fold", "bad version"})
    if (body.find(t) != std::string::npos) return true;
  return false;
}

// wgserverd with exactly these arguments (the Daemon helper always listens on loopback), stderr to `log`.
class Wgserverd {
 public:
  Wgserverd(std::vector<std::string> args, std::string log) : log_(std::move(log)) {
    args.insert(args.begin(), WGSERVERD_PATH);
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    pid_ = ::fork();
    if (pid_ == 0) {
      const int fd = ::open(log_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (fd >= 0) ::dup2(fd, STDERR_FILENO);
      ::execv(argv[0], argv.data());
      ::_exit(127);
    }
  }
  ~Wgserverd() {
    if (pid_ > 0) {
      ::kill(pid_, SIGKILL);
      wait();
    }
  }
  void signal(int sig) { ::kill(pid_, sig); }
  // Its exit code once it exits (within 20 s), else -1.
  int wait() {
    int st = 0;
    const bool done = wait_for([&] { return ::waitpid(pid_, &st, WNOHANG) == pid_; }, std::chrono::seconds(20));
    if (!done) return -1;
    pid_ = -1;
    return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
  }
  std::string log() const {
    std::ifstream in(log_);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }

 private:
  std::string log_;
  pid_t pid_ = -1;
};

// The socket-free handler on a temp store, for what needs no daemon.
struct InProcess {
  TempDir dir;
  wetgran::server::Store store{dir.file("h.db")};
  wetgran::server::RunQueue queue{store};
  wetgran::server::LocalExecutor executor{0, wetgran::server::LocalOptions{}, queue};
  wetgran::server::Api api{store, queue, wetgran::server::ApiOptions{}};
  InProcess() { queue.attach(executor); }
  wetgran::server::HttpResponse post(const std::string& target, const std::string& body) {
    wetgran::server::HttpRequest r;
    r.method = "POST";
    r.target = target;
    r.body = body;
    r.headers.emplace_back("content-type", "application/json");
    return api.handle(r);
  }
};

}  // namespace

TEST(HostileInput, RoutesTakeExactlyTheQueryParametersOfTheOpenApiDocument) {
  InProcess f;
  const auto doc = nlohmann::json::parse(wetgran::server::openapi_document());
  auto resolve = [&](const nlohmann::json& p) {
    if (!p.contains("$ref")) return p;
    const std::string ref = p["$ref"];
    return doc["components"]["parameters"][ref.substr(ref.rfind('/') + 1)];
  };
  int checked = 0;
  for (auto [method, pattern] : f.api.router().routes()) {
    std::string m = method;
    for (auto& c : m) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    const auto& item = doc["paths"][pattern];
    std::vector<std::string> documented;
    for (const auto* list : {&item, &item[m]})
      if (list->contains("parameters"))
        for (const auto& p : (*list)["parameters"])
          if (resolve(p)["in"] == "query") documented.push_back(resolve(p)["name"]);
    auto declared = f.api.router().query_parameters(method, pattern);
    std::sort(documented.begin(), documented.end());
    std::sort(declared.begin(), declared.end());
    EXPECT_EQ(declared, documented) << method << " " << pattern;
    ++checked;
  }
  EXPECT_EQ(checked, 28);
}

TEST(HostileInput, EveryEndpointRefusesAnUnknownQueryParameter) {
  TempDir dir;
  std::filesystem::create_directories(dir.path() / "web");
  std::ofstream(dir.path() / "web" / "index.html") << "<!doctype html><title>wetgran</title>";
  Daemon d(dir, {"--workers", "0", "--web-root", (dir.path() / "web").string()});
  d.start();
  auto c = d.client();
  const std::string id = c.post_json("/v1/runs", tiny_run(7)).json()["id"];
  const std::string sweep = c.post_json("/v1/sweeps", {{"phi", {0.7}}, {"eps", {0.05}}, {"shear_rate", {0.1}},
                                                       {"L", 8}}).json()["id"];
  const std::string before = c.get("/v1/runs?limit=1000").body + c.get("/v1/sweeps").body;
  const auto doc = c.get("/v1/openapi.json").json();
  int checked = 0;
  for (const auto& [path, item] : doc["paths"].items()) {
    for (const auto& [method, op] : item.items()) {
      if (method == "parameters") continue;
      std::string target = path;
      if (auto p = target.find("{id}"); p != std::string::npos)
        target.replace(p, 4, path.starts_with("/v1/sweeps") ? sweep : id);
      target += "?bogus_param=1";
      std::string m = method;
      for (auto& ch : m) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
      std::string body;
      if (target.starts_with("/v1/runs?")) body = tiny_run(8).dump();
      if (target.starts_with("/v1/sweeps?")) body = R"({"phi": 0.7, "eps": 0.05, "shear_rate": 0.2})";
      const auto r = c.request(m, target, body, {{"Content-Type", "application/json"}});
      SCOPED_TRACE(m + " " + target);
      EXPECT_EQ(r.status, 400) << r.body;
      auto p = nlohmann::json::parse(r.body, nullptr, false);
      EXPECT_EQ(p["field"], "bogus_param") << r.body;
      ++checked;
    }
  }
  EXPECT_EQ(checked, 28);
  for (const std::string page : {"/", "/index.html?v=1", "/?v=1"}) {
    const auto r = c.get(page);
    EXPECT_EQ(r.status, page == "/" ? 200 : 400) << page << " " << r.body;
  }
  EXPECT_EQ(c.get("/v1/runs?limit=1000").body + c.get("/v1/sweeps").body, before);
}

TEST(HostileInput, JsonErrorsGiveTheByteOffsetAndTheFieldInOurWords) {
  InProcess f;
  struct Case {
    std::string body;
    int status;
    std::string field, detail_part;
  };
  const std::vector<Case> cases = {
      {R"({"phi": 0.7,)", 400, "(body)", "ends at byte offset 12"},
      {R"({"phi": 0.7 x})", 400, "(body)", "'x' at byte offset 12"},
      {"{\"\xff\": 1}", 400, "(body)", "byte 0xff at byte offset 2"},
      {R"({"phi": tru})", 400, "(body)", "at byte offset 11"},
      {R"({"phi": 1e999})", 422, "phi", "too large"},
      {R"({"profiles": {"a": [1, 2, 1e400]}})", 422, "profiles.a[2]", "too large"},
      {R"(1e999)", 422, "(body)", "too large"},
      {R"({"frame": {"x": 1, "y": 2, "x": 3}})", 400, "frame.x", "more than once"},
      {R"({"a": 1, "b": {"a": 2}})", 422, "a", ""},  // same key in two objects is no duplicate
      {std::string(65, '[') + std::string(65, ']'), 400, "(body)", "nested too deeply"},
      {R"({"phi": 0.7, "x": )" + std::string(63, '[') + std::string(63, ']') + "}", 422, "x", ""},
  };
  for (const auto& tc : cases) {
    SCOPED_TRACE(tc.body);
    const auto r = f.post("/v1/runs", tc.body);
    EXPECT_EQ(r.status, tc.status) << r.body;
    const auto p = nlohmann::json::parse(r.body);
    EXPECT_EQ(p["field"], tc.field) << r.body;
    EXPECT_NE(p["detail"].get<std::string>().find(tc.detail_part), std::string::npos) << r.body;
    EXPECT_FALSE(has_library_text(r.body)) << r.body;
  }
  EXPECT_EQ(f.store.runs().state_counts().at("queued"), 0);
}

TEST(HostileInput, HostHeaderRequiredOnceOnHttp11) {
  TempDir dir;
  Daemon d(dir, {"--workers", "0"});
  d.start();
  auto c = d.client();
  const std::vector<std::pair<std::string, int>> cases = {
      {"GET /v1/health HTTP/1.1\r\n\r\n", 400},
      {"GET /v1/health HTTP/1.1\r\nHost: a\r\nHost: b\r\n\r\n", 400},
      {"GET /v1/health HTTP/1.1\r\nHost: a b\r\n\r\n", 400},
      {"GET /v1/health HTTP/1.1\r\nHost: user@evil\r\n\r\n", 400},
      {"GET /v1/health HTTP/1.0\r\nHost: a\r\nHost: b\r\n\r\n", 400},
      {"GET /v1/health HTTP/1.0\r\n\r\n", 200},
      {"GET /v1/health HTTP/1.1\r\nHost: localhost:8080\r\nConnection: close\r\n\r\n", 200},
      {"GET /v1/health HTTP/1.1\r\nHost: [::1]:8080\r\nConnection: close\r\n\r\n", 200},
  };
  for (const auto& [request, status] : cases) {
    SCOPED_TRACE(request);
    const std::string reply = c.raw(request);
    EXPECT_EQ(raw_status(reply), status) << reply;
    if (status == 400) {
      EXPECT_EQ(raw_problem(reply)["field"], "Host") << reply;
    }
  }
  // A POST without Host stores nothing.
  const std::string body = tiny_run().dump();
  const std::string reply = c.raw("POST /v1/runs HTTP/1.1\r\nContent-Type: application/json\r\nContent-Length: " +
                                  std::to_string(body.size()) + "\r\n\r\n" + body);
  EXPECT_EQ(raw_status(reply), 400) << reply;
  EXPECT_EQ(c.get("/v1/health").json()["runs"]["queued"], 0);
}

TEST(HostileInput, MalformedHttpIsRefusedInOurWords) {
  TempDir dir;
  Daemon d(dir, {"--workers", "0"});
  d.start();
  auto c = d.client();
  struct Case {
    std::string request;
    int status;
    std::string field;
  };
  const std::vector<Case> cases = {
      {"G(T /v1/health HTTP/1.1\r\nHost: a\r\n\r\n", 400, "method"},
      {"GET /v1/health HTTP/9.Z\r\nHost: a\r\n\r\n", 400, "version"},
      {"GET /v1/health HTTP/1.1\r\nHost: a\r\nBad Name: x\r\n\r\n", 400, "headers"},
      {"POST /v1/runs HTTP/1.1\r\nHost: a\r\nContent-Length: 2\r\nContent-Length: 3\r\n\r\n{}", 400, "Content-Length"},
      {"POST /v1/runs HTTP/1.1\r\nHost: a\r\nContent-Length: x\r\n\r\n", 400, "Content-Length"},
      {"POST /v1/runs HTTP/1.1\r\nHost: a\r\nTransfer-Encoding: chunked\r\n\r\nzz\r\n", 400, "body"},
      {"POST /v1/runs HTTP/1.1\r\nHost: a\r\nTransfer-Encoding: gzip\r\n\r\n{}", 400, "Transfer-Encoding"},
      {"POST /v1/runs HTTP/1.1\r\nHost: a\r\nContent-Length: 2\r\nTransfer-Encoding: chunked\r\n\r\n2\r\n{}\r\n0\r\n",
       400, "Transfer-Encoding"},
      {"OPTIONS * HTTP/1.1\r\nHost: a\r\nConnection: close\r\n\r\n", 400, "target"},
      {"BREW /v1/runs HTTP/1.1\r\nHost: a\r\nConnection: close\r\n\r\n", 405, "method"},
      {"GET /v1/health HTTP/1.1\r\nHost: a\r\nX-Long: " + std::string(20000, 'a') + "\r\n\r\n", 431, "headers"},
      {"GET /v1/" + std::string(15000, 'a') + " HTTP/1.1\r\nHost: a\r\nConnection: close\r\n\r\n", 404, "path"},
  };
  for (const auto& tc : cases) {
    SCOPED_TRACE(tc.request.substr(0, 80));
    const std::string reply = c.raw(tc.request);
    EXPECT_EQ(raw_status(reply), tc.status) << reply.substr(0, 400);
    const auto p = raw_problem(reply);
    ASSERT_TRUE(p.is_object()) << reply.substr(0, 400);
    EXPECT_EQ(p["field"], tc.field) << reply.substr(0, 400);
    EXPECT_TRUE(p["allowed"].is_string()) << reply.substr(0, 400);
    EXPECT_FALSE(has_library_text(reply)) << reply.substr(0, 400);
  }
  EXPECT_EQ(c.get("/v1/health").status, 200);
}

TEST(HostileInput, BearerSchemeInAnyCase) {
  TempDir dir;
  std::ofstream(dir.file("token")) << "s3cret-token\n";
  Daemon d(dir, {"--workers", "0", "--token-file", dir.file("token")});
  d.start();
  auto c = d.client();
  auto submit = [&](const std::string& auth, int seed) {
    return c.post_json("/v1/runs", tiny_run(seed), {{"Authorization", auth}}).status;
  };
  EXPECT_EQ(submit("bearer s3cret-token", 1), 202);
  EXPECT_EQ(submit("BEARER s3cret-token", 2), 202);
  EXPECT_EQ(submit("BeArEr s3cret-token", 3), 202);
  EXPECT_EQ(submit("Bearer  s3cret-token", 4), 202);  // 1*SP before the credentials
  EXPECT_EQ(submit("bearer s3cret-tokeN", 5), 401);
  EXPECT_EQ(submit("bearer s3cret-token-and-more", 5), 401);
  EXPECT_EQ(submit("bearers3cret-token", 5), 401);
  EXPECT_EQ(submit("Basic s3cret-token", 5), 401);
  EXPECT_EQ(submit("s3cret-token", 5), 401);
  EXPECT_EQ(submit("bearer", 5), 401);
  EXPECT_EQ(c.get("/v1/health").json()["runs"]["queued"], 4);
}

TEST(HostileInput, OpenWritesAreWarnedAboutAndRefusedBeyondLoopback) {
  TempDir dir;
  {
    Daemon d(dir, {"--workers", "0"});
    d.start();
    EXPECT_EQ(d.client().get("/v1/health").json()["auth"], "none");
    EXPECT_EQ(d.terminate(), 0);
    EXPECT_NE(d.log().find("writes are open"), std::string::npos) << d.log();
  }
  {
    std::ofstream(dir.file("token")) << "t0ken\n";
    Daemon d(dir, {"--workers", "0", "--token-file", dir.file("token")});
    d.start();
    EXPECT_EQ(d.terminate(), 0);
    EXPECT_EQ(d.log().find("writes are open"), std::string::npos) << d.log();
  }
  const std::vector<std::string> common = {"--db", dir.file("open.db"), "--workers", "0"};
  auto with = [&](std::vector<std::string> more) {
    more.insert(more.begin(), common.begin(), common.end());
    return more;
  };
  for (const std::string address : {"0.0.0.0:0", "[::]:0"}) {
    Wgserverd d(with({"--listen", address}), dir.file("refused.log"));
    EXPECT_EQ(d.wait(), 2) << d.log();
    EXPECT_NE(d.log().find("--token-file"), std::string::npos) << d.log();
    EXPECT_NE(d.log().find("--allow-open-writes"), std::string::npos) << d.log();
  }
  {
    std::ofstream(dir.file("token")) << "t0ken\n";
    Wgserverd d(with({"--listen", "0.0.0.0:0", "--token-file", dir.file("token"), "--port-file", dir.file("p1")}),
                dir.file("token.log"));
    EXPECT_TRUE(wait_for([&] { return std::filesystem::exists(dir.file("p1")); }, std::chrono::seconds(20))) << d.log();
    d.signal(SIGTERM);
    EXPECT_EQ(d.wait(), 0) << d.log();
  }
  {
    Wgserverd d(with({"--listen", "0.0.0.0:0", "--allow-open-writes", "--port-file", dir.file("p2")}),
                dir.file("allowed.log"));
    unsigned port = 0;
    EXPECT_TRUE(wait_for([&] { return static_cast<bool>(std::ifstream(dir.file("p2")) >> port); },
                         std::chrono::seconds(20)))
        << d.log();
    ASSERT_GT(port, 0u);
    EXPECT_EQ(Client(static_cast<unsigned short>(port)).get("/v1/health").json()["auth"], "none");
    d.signal(SIGTERM);
    EXPECT_EQ(d.wait(), 0) << d.log();
    EXPECT_NE(d.log().find("writes are open"), std::string::npos) << d.log();
  }
}

TEST(HostileInput, AnAddressInUseExitsSevenSayingSo) {
  TempDir dir;
  Daemon holder(dir, {"--workers", "0"}, "holder.db");
  holder.start();
  const std::string address = "127.0.0.1:" + std::to_string(holder.port());
  Wgserverd d({"--db", dir.file("second.db"), "--workers", "0", "--listen", address}, dir.file("in-use.log"));
  EXPECT_EQ(d.wait(), 7) << d.log();
  EXPECT_NE(d.log().find("cannot listen on " + address), std::string::npos) << d.log();
}
