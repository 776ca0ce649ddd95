// wgbench_api: API benchmark. Fills a store with synthetic done runs (through the Store class, with
// realistic digests made by the analysis layer from synthetic results), starts wgserverd on it
// (--workers 0) and measures submits per second and the latency of GET /v1/runs/{id}, GET /v1/fits
// and GET /v1/shear-bands over loopback HTTP with keep-alive connections.
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <nlohmann/json.hpp>

#include "wetgran/support/gzip.h"
#include "store/ingest.h"
#include "store/store.h"
#include "wetgran/run/run_cost.h"
#include "wetgran/run/run_spec.h"

namespace beast = boost::beast;
namespace http = beast::http;
namespace net = boost::asio;
using tcp = net::ip::tcp;
using Clock = std::chrono::steady_clock;
using namespace wetgran::server;

namespace {

// A synthetic result with the fields the analysis layer reads (docs/result-format.md), noisy but uniform shear.
nlohmann::json synthetic_result(const wetgran::RunSpec& spec, std::mt19937_64& rng, int snapshots) {
  std::normal_distribution<double> noise(0.0, 1.0);
  const double gd = spec.shear_rate, L = spec.L;
  const double a = 0.09, b = 6.0;
  nlohmann::json r;
  r["schema_version"] = 1;
  r["engine_version"] = wetgran::kEngineVersion;
  r["status"] = "ok";
  r["params"] = wetgran::to_json(spec);
  const int N = static_cast<int>(wetgran::estimate_cost(spec).disks);
  r["N"] = N;
  r["N_small"] = N / 2;
  r["N_large"] = N / 2;
  r["phi_actual"] = spec.phi;
  r["n_a"] = N / (L * L);
  r["dt"] = 1e-3;
  r["steps"] = 100000;
  r["neighbor_rebuilds"] = 1000;
  r["cpu_seconds"] = 100.0;
  r["wall_seconds"] = 100.0;
  auto snaps = nlohmann::json::array();
  for (int k = 0; k < snapshots; ++k) {
    auto stress = [&](double scale) {
      const double s = a + b * gd * gd;
      return nlohmann::json{{"xx", 1.05 * s + scale * noise(rng)}, {"xy", s + scale * noise(rng)},
                            {"yx", s + scale * noise(rng)},        {"yy", 1.07 * s + scale * noise(rng)}};
    };
    std::vector<double> v(10), vw(10), dens(10, spec.phi);
    const bool band = std::uniform_real_distribution<double>(0, 1)(rng) < 0.2;
    for (int i = 0; i < 10; ++i) {
      const double w = gd * ((i + 0.5) * L / 10 - L / 2);
      v[i] = w * (band ? 1.8 : 1.0 + 0.05 * noise(rng));
      vw[i] = w * (band ? 1.6 : 1.0 + 0.02 * noise(rng));
    }
    nlohmann::json s;
    s["strain"] = spec.strain_skip + (spec.strain - spec.strain_skip) * k / std::max(1, snapshots - 1);
    s["time"] = s["strain"].get<double>() / std::max(gd, 1e-9);
    s["stress"] = stress(0.02);
    s["stress"]["kinetic"] = stress(0.001);
    s["stress"]["contact"] = stress(0.02);
    s["stripes"] = {{"v_y", v}, {"density", dens}, {"density_small", dens}, {"density_large", dens},
                    {"temperature", std::vector<double>(10, 1e-4)}};
    s["bridges"] = N;
    s["ruptures"] = 10 * k;
    s["energy"] = {{"kinetic", 1.0}, {"elastic", 0.1}, {"capillary", 0.5}, {"total", 1.6},
                   {"work_shear", 10.0 * k}, {"dissipated", 0.5 * k}, {"residual", 0.0}};
    s["window"] = {{"stress", stress(0.005)}, {"v_y", vw}, {"steps", 100}};
    snaps.push_back(std::move(s));
  }
  r["snapshots"] = std::move(snaps);
  const double s = a + b * gd * gd;
  r["summary"] = {{"stress_mean", {{"xx", s}, {"xy", s}, {"yx", s}, {"yy", s}}},
                  {"window_stress_mean", {{"xx", s}, {"xy", s}, {"yx", s}, {"yy", s}}},
                  {"nu_measured", 1.9},
                  {"ruptures", 1000},
                  {"bridges_mean", 2.0},
                  {"energy_error_max", 1e-4},
                  {"energy_balance_residual", 0.01}};
  return r;
}

class Connection {
 public:
  explicit Connection(unsigned short port) : stream_(ioc_) {
    stream_.connect(tcp::endpoint(net::ip::make_address("127.0.0.1"), port));
    stream_.socket().set_option(tcp::no_delay(true));
  }
  int request(http::verb verb, const std::string& target, const std::string& body = {}) {
    http::request<http::string_body> req{verb, target, 11};
    req.set(http::field::host, "127.0.0.1");
    if (verb == http::verb::post) {
      req.set(http::field::content_type, "application/json");
      req.body() = body;
      req.prepare_payload();
    }
    http::write(stream_, req);
    http::response<http::string_body> res;
    http::read(stream_, buffer_, res);
    last_body_ = std::move(res.body());
    return static_cast<int>(res.result_int());
  }
  const std::string& body() const { return last_body_; }

 private:
  net::io_context ioc_;
  beast::tcp_stream stream_;
  beast::flat_buffer buffer_;
  std::string last_body_;
};

struct Stats {
  double median_ms = 0, p99_ms = 0, max_ms = 0;
};

Stats stats(std::vector<double> ms) {
  std::sort(ms.begin(), ms.end());
  Stats s;
  if (ms.empty()) return s;
  s.median_ms = ms[ms.size() / 2];
  s.p99_ms = ms[std::min(ms.size() - 1, static_cast<std::size_t>(std::ceil(0.99 * ms.size())) - 1)];
  s.max_ms = ms.back();
  return s;
}

template <class F>
Stats time_requests(int n, F&& f) {
  std::vector<double> ms;
  ms.reserve(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const auto t0 = Clock::now();
    f(i);
    ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
  }
  return stats(std::move(ms));
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"wgbench_api: benchmark of the wgserverd API on a store with many done runs"};
  int runs = 10000, submits = 2000, queries = 300, threads = 4, snapshots = 40;
  std::string dir = "", server = WGSERVERD_PATH;
  app.add_option("--runs", runs, "synthetic done runs in the store")->capture_default_str();
  app.add_option("--submits", submits, "runs submitted over HTTP")->capture_default_str();
  app.add_option("--queries", queries, "requests per measured GET endpoint")->capture_default_str();
  app.add_option("--threads", threads, "client threads for the submit phase")->capture_default_str();
  app.add_option("--snapshots", snapshots, "snapshots per synthetic result")->capture_default_str();
  app.add_option("--dir", dir, "work directory (default: a new temp dir, removed afterwards)");
  app.add_option("--server", server, "wgserverd binary")->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  const bool own_dir = dir.empty();
  if (own_dir) {
    std::string tmpl = (std::filesystem::temp_directory_path() / "wgbench-XXXXXX").string();
    if (!mkdtemp(tmpl.data())) return 1;
    dir = tmpl;
  }
  const std::string db = dir + "/bench.db";
  std::filesystem::remove(db);

  // Grid: 10 phi x 4 eps x 5 shear rates x 2 L x seeds; a fit point (phi, eps, L) holds 5 rates x seeds runs.
  const std::vector<double> phis = {0.5, 0.55, 0.6, 0.65, 0.7, 0.75, 0.78, 0.8, 0.82, 0.84};
  const std::vector<double> epss = {0.01, 0.02, 0.05, 0.1};
  const std::vector<double> rates = {0.005, 0.01, 0.02, 0.04, 0.08};
  const std::vector<double> Ls = {20, 40};
  const int per_seed = static_cast<int>(phis.size() * epss.size() * rates.size() * Ls.size());
  const int seeds = std::max(1, (runs + per_seed - 1) / per_seed);
  std::vector<std::string> ids;
  {
    const auto t0 = Clock::now();
    Store store(db);
    std::mt19937_64 rng(1);
    // Synthetic results are costly to digest: make a few templates per shear rate and vary the spec.
    int made = 0;
    for (int seed = 1; seed <= seeds && made < runs; ++seed)
      for (double L : Ls)
        for (double eps : epss)
          for (double phi : phis)
            for (double gd : rates) {
              if (made >= runs) break;
              wetgran::RunSpec spec;
              spec.phi = phi;
              spec.eps = eps;
              spec.shear_rate = gd;
              spec.L = L;
              spec.seed = static_cast<std::uint64_t>(seed);
              const std::string id = wetgran::spec_hash(spec);
              Completion c = make_completion(synthetic_result(spec, rng, snapshots), id, 100.0, 100.0);
              if (store.runs().import_done(spec, 0, c, 1.7e9 + made)) {
                ids.push_back(id);
                ++made;
              }
            }
    std::printf("store: %d synthetic done runs (%d seeds per point, %d snapshots each) in %.1f s, %.1f MB\n", made,
                seeds, snapshots, std::chrono::duration<double>(Clock::now() - t0).count(),
                static_cast<double>(std::filesystem::file_size(db)) / 1e6);
  }

  // Start the daemon on that store.
  const std::string port_file = dir + "/port";
  std::filesystem::remove(port_file);
  const pid_t pid = fork();
  if (pid == 0) {
    const std::string log = dir + "/wgserverd.log";
    std::freopen(log.c_str(), "w", stderr);
    execl(server.c_str(), server.c_str(), "--db", db.c_str(), "--listen", "127.0.0.1:0", "--port-file",
          port_file.c_str(), "--workers", "0", "--log-level", "warn", "--http-threads", "2", nullptr);
    _exit(127);
  }
  unsigned short port = 0;
  for (int i = 0; i < 500 && port == 0; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    std::ifstream in(port_file);
    unsigned p = 0;
    if (in >> p) port = static_cast<unsigned short>(p);
  }
  if (port == 0) {
    std::fprintf(stderr, "wgserverd did not start (see %s/wgserverd.log)\n", dir.c_str());
    return 1;
  }
  int rc = 0;
  try {
    // Submits: new runs from several client threads, one keep-alive connection each.
    std::atomic<int> next{0}, accepted{0};
    const auto t0 = Clock::now();
    std::vector<std::thread> pool;
    for (int t = 0; t < threads; ++t)
      pool.emplace_back([&] {
        Connection c(port);
        for (int i = next++; i < submits; i = next++) {
          nlohmann::json spec = {{"phi", 0.7}, {"eps", 0.05}, {"shear_rate", 0.01}, {"L", 20}, {"seed", 100000 + i}};
          if (c.request(http::verb::post, "/v1/runs", spec.dump()) == 202) ++accepted;
        }
      });
    for (auto& t : pool) t.join();
    const double submit_s = std::chrono::duration<double>(Clock::now() - t0).count();
    std::printf("submits: %d accepted in %.2f s = %.0f submits/s (%d client threads)\n", accepted.load(), submit_s,
                accepted / submit_s, threads);

    Connection c(port);
    std::mt19937 rng(2);
    auto get_run = time_requests(queries, [&](int) {
      if (c.request(http::verb::get, "/v1/runs/" + ids[rng() % ids.size()]) != 200) throw std::runtime_error("get run");
    });
    std::printf("GET /v1/runs/{id}:           median %.3f ms, p99 %.3f ms, max %.3f ms\n", get_run.median_ms,
                get_run.p99_ms, get_run.max_ms);
    // Fits: first every point once (cold: digests loaded from SQLite, fit computed), then repeated
    // queries (warm: served from the per-slice cache, valid until a run of the slice becomes done).
    std::vector<std::string> points;
    for (double L : Ls)
      for (double eps : epss)
        for (double phi : phis)
          points.push_back("/v1/fits?phi=" + nlohmann::json(phi).dump() + "&eps=" + nlohmann::json(eps).dump() +
                           "&L=" + nlohmann::json(L).dump());
    std::size_t fit_runs = 0;
    auto fit_cold = time_requests(static_cast<int>(points.size()), [&](int i) {
      if (c.request(http::verb::get, points[static_cast<std::size_t>(i)]) != 200)
        throw std::runtime_error("fit: " + c.body());
      fit_runs = nlohmann::json::parse(c.body())["runs_done"].get<std::size_t>();
    });
    std::printf("GET /v1/fits?phi&eps&L cold:  median %.3f ms, p99 %.3f ms, max %.3f ms (%zu points, %zu runs each)\n",
                fit_cold.median_ms, fit_cold.p99_ms, fit_cold.max_ms, points.size(), fit_runs);
    auto fit = time_requests(queries, [&](int) {
      if (c.request(http::verb::get, points[rng() % points.size()]) != 200) throw std::runtime_error("fit: " + c.body());
    });
    std::printf("GET /v1/fits?phi&eps&L warm:  median %.3f ms, p99 %.3f ms, max %.3f ms\n", fit.median_ms, fit.p99_ms,
                fit.max_ms);
    std::vector<std::string> slices;
    for (double L : Ls)
      for (double eps : epss)
        slices.push_back("eps=" + nlohmann::json(eps).dump() + "&L=" + nlohmann::json(L).dump());
    auto fit_all = time_requests(static_cast<int>(slices.size()), [&](int i) {
      const std::string q = "/v1/fits?" + slices[static_cast<std::size_t>(i)] + "&filter=amplitude&window=true";
      if (c.request(http::verb::get, q) != 200) throw std::runtime_error("fits: " + c.body());
    });
    std::printf("GET /v1/fits?eps&L (10 phi) cold: median %.3f ms, max %.3f ms (%zu slices)\n", fit_all.median_ms,
                fit_all.max_ms, slices.size());
    auto bands_cold = time_requests(static_cast<int>(slices.size()), [&](int i) {
      if (c.request(http::verb::get, "/v1/shear-bands?" + slices[static_cast<std::size_t>(i)]) != 200)
        throw std::runtime_error("bands: " + c.body());
    });
    std::printf("GET /v1/shear-bands?eps&L cold: median %.3f ms, max %.3f ms (%d runs per slice)\n",
                bands_cold.median_ms, bands_cold.max_ms, static_cast<int>(ids.size() / slices.size()));
    auto bands = time_requests(queries, [&](int) {
      if (c.request(http::verb::get, "/v1/shear-bands?" + slices[rng() % slices.size()]) != 200)
        throw std::runtime_error("bands: " + c.body());
    });
    std::printf("GET /v1/shear-bands?eps&L warm: median %.3f ms, p99 %.3f ms, max %.3f ms\n", bands.median_ms,
                bands.p99_ms, bands.max_ms);
    auto list = time_requests(queries, [&](int) {
      if (c.request(http::verb::get, "/v1/runs?state=done&limit=100") != 200) throw std::runtime_error("list");
    });
    std::printf("GET /v1/runs?state=done&limit=100: median %.3f ms, p99 %.3f ms\n", list.median_ms, list.p99_ms);
    std::printf("targets: fit p99 < 50 ms: %s (cold p99 %.1f ms, warm p99 %.1f ms); >= 1000 submits/s: %s\n",
                std::max(fit.p99_ms, fit_cold.p99_ms) < 50 ? "met" : "MISSED", fit_cold.p99_ms, fit.p99_ms,
                accepted / submit_s >= 1000 ? "met" : "MISSED");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "benchmark failed: %s\n", e.what());
    rc = 1;
  }
  kill(pid, SIGTERM);
  int st = 0;
  waitpid(pid, &st, 0);
  if (own_dir) std::filesystem::remove_all(dir);
  return rc;
}
