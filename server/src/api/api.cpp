#include "api/api.h"

#include <boost/beast/core/string.hpp>
#include <nlohmann/json.hpp>

#include "daemon/analysis_caches.h"
#include "daemon/analysis_pool.h"
#include "api/api_support.h"
#include "api/health_answer.h"
#include "daemon/clock.h"
#include "daemon/log.h"
#include "api/openapi.h"
#include "http/problem.h"
#include "api/run_filter_query.h"
#include "exec/run_queue.h"
#include "store/store.h"
#include "wetgran/parameters/analysis_options.h"
#include "wetgran/parameters/defaults_document.h"
#include "wetgran/run/run_spec.h"

#ifndef WETGRAN_VERSION
#define WETGRAN_VERSION "0.0.0"
#endif

namespace wetgran::server {

Api::Api(Store& store, RunQueue& queue, ApiOptions options, AnalysisPool* analysis_pool)
    : store_(store),
      queue_(queue),
      options_(std::move(options)),
      static_(options_.web_root),
      started_(steady_now()),
      caches_(std::make_unique<AnalysisCaches>()),
      analysis_pool_(analysis_pool),
      large_responses_(std::make_unique<LargeResponses>(options_.max_large_responses)) {
  // Each route with the query parameters it takes (the OpenAPI document lists the same).
  using Q = const Query&;
  using P = const PathParams&;
  using R = const HttpRequest&;
  auto& r = router_;
  r.add("POST", "/v1/runs", {}, [this](R q, Q, P) { return submit_run(q); });
  const auto filters_and = [](std::vector<std::string> more) {
    std::vector<std::string> names = run_filter_names();
    names.insert(names.end(), more.begin(), more.end());
    return names;
  };
  r.add("GET", "/v1/runs", filters_and({"limit", "cursor"}), [this](R, Q q, P) { return list_runs(q); });
  r.add("GET", "/v1/runs/{id}", {}, [this](R, Q, P p) { return get_run(p[0]); });
  r.add("DELETE", "/v1/runs/{id}", {}, [this](R, Q, P p) { return cancel_run(p[0]); });
  r.add("GET", "/v1/runs/{id}/result", {}, [this](R q, Q, P p) { return get_result(q, p[0], false); });
  r.add("GET", "/v1/runs/{id}/frame", {}, [this](R q, Q, P p) { return get_result(q, p[0], true); });
  r.add("POST", "/v1/runs/{id}/retry", {}, [this](R, Q, P p) { return retry_run(p[0]); });
  r.add("POST", "/v1/runs/{id}/extend", {}, [this](R q, Q, P p) { return extend_run(q, p[0]); });
  r.add("POST", "/v1/sweeps", {}, [this](R q, Q, P) { return submit_sweep(q); });
  r.add("GET", "/v1/sweeps", {"limit", "cursor"}, [this](R, Q q, P) { return list_sweeps(q); });
  r.add("GET", "/v1/sweeps/{id}", {"runs"}, [this](R, Q q, P p) { return get_sweep(q, p[0]); });
  r.add("DELETE", "/v1/sweeps/{id}", {}, [this](R, Q, P p) { return cancel_sweep(p[0]); });
  r.add("POST", "/v1/sweeps/{id}/retry", {}, [this](R, Q, P p) { return retry_sweep(p[0]); });
  r.add("POST", "/v1/studies", {}, [this](R q, Q, P) { return submit_study(q); });
  r.add("GET", "/v1/studies", {"limit", "cursor"}, [this](R, Q q, P) { return list_studies(q); });
  r.add("GET", "/v1/studies/{id}", {}, [this](R, Q, P p) { return get_study(p[0]); });
  r.add("DELETE", "/v1/studies/{id}", {}, [this](R, Q, P p) { return cancel_study(p[0]); });
  // The analysis routes: the point, the run filters that choose among its runs, then the route's options.
  const auto point_and = [](std::vector<std::string> options) {
    std::vector<std::string> names = {"phi", "eps", "L"};
    for (auto& name : run_selection_names()) names.push_back(std::move(name));
    names.insert(names.end(), options.begin(), options.end());
    return names;
  };
  r.add("GET", "/v1/fits", point_and(analysis_option_names()), [this](R, Q q, P) { return fits(q); },
        RouteThread::AnalysisPool);
  r.add("GET", "/v1/shear-bands", point_and(band_option_names()), [this](R, Q q, P) { return shear_bands(q); },
        RouteThread::AnalysisPool);
  r.add("GET", "/v1/runs/{id}/acceptance", filter_option_names(), [this](R, Q q, P p) { return acceptance(q, p[0]); },
        RouteThread::AnalysisPool);
  std::vector<std::string> export_query = filters_and({"run", "per", "format", "stripe_profiles"});
  for (const auto& name : analysis_option_names()) export_query.push_back(name);
  r.add("GET", "/v1/export", export_query, [this](R, Q q, P) { return export_rows(q); });
  r.add("GET", "/v1/export/columns", {"protocol", "per", "stripe_profiles"},
        [this](R, Q q, P) { return export_columns_document(q); });
  r.add("GET", "/v1/critical-forces", point_and({}), [this](R, Q q, P) { return critical_forces(q); },
        RouteThread::AnalysisPool);
  r.add("GET", "/v1/stress-flow", point_and({}), [this](R, Q q, P) { return stress_flow(q); },
        RouteThread::AnalysisPool);
  std::vector<std::string> universality_query = {"L"};
  for (auto& name : run_selection_names()) universality_query.push_back(std::move(name));
  r.add("GET", "/v1/universality", universality_query, [this](R, Q q, P) { return universality(q); }, RouteThread::AnalysisPool);
  r.add("GET", "/v1/defaults", {}, [](R, Q, P) { return json_response(200, defaults_document()); });
  r.add("GET", "/v1/health", {}, [this](R, Q, P) { return health(); });
  r.add("GET", "/v1/openapi.json", {}, [this](R, Q, P) { return openapi(); });
}

Api::~Api() = default;

// "Authorization: <scheme> <token>": the scheme "Bearer" in any case (RFC 9110 §11.1), then one or more
// spaces and the token, compared in time independent of where it differs.
void Api::check_token(const HttpRequest& req) const {
  if (!options_.token) return;
  const auto auth = req.header("authorization");
  const std::string& expected = *options_.token;
  bool ok = false;
  if (auth) {
    const auto space = auth->find(' ');
    const std::string_view scheme = auth->substr(0, space);
    std::string_view credentials = space == std::string_view::npos ? std::string_view() : auth->substr(space);
    while (!credentials.empty() && credentials.front() == ' ') credentials.remove_prefix(1);
    ok = boost::beast::iequals(scheme, "bearer") && credentials.size() == expected.size();
    if (ok) {
      unsigned diff = 0;  // constant time in the token length
      for (std::size_t i = 0; i < expected.size(); ++i)
        diff |= static_cast<unsigned>(static_cast<unsigned char>(credentials[i]) ^
                                      static_cast<unsigned char>(expected[i]));
      ok = diff == 0;
    }
  }
  if (!ok)
    throw ApiError(401, "unauthorized",
                   auth ? "the bearer token is not valid" : "this request changes the store and needs a bearer token",
                   "Authorization", "Bearer <token from --token-file>");
}

HttpResponse Api::handle(const HttpRequest& req) const {
  std::string instance = req.target.substr(0, req.target.find('?'));
  try {
    const Target t = parse_target(req.target);
    instance = t.path;
    const bool api = !t.segments.empty() && t.segments[0] == "v1";
    if (!api) {
      if (req.method != "GET" && req.method != "HEAD") {
        ApiError e(405, "method-not-allowed", "method " + req.method + " is not allowed on the web page", "method",
                   "GET, HEAD");
        auto resp = problem_response(405, problem_json(e, instance));
        resp.set("Allow", "GET, HEAD");
        return resp;
      }
      const Query none(t.query, {});  // the web page's files take no query parameters
      return static_.serve(t.segments);
    }
    const auto m = router_.match(req.method, t.segments);
    if (!m.path_known) throw not_found("no API endpoint " + t.path, "path", "see /v1/openapi.json");
    if (!m.handler) {
      ApiError e(405, "method-not-allowed", "method " + req.method + " is not allowed on " + t.path, "method",
                 m.allowed);
      auto resp = problem_response(405, problem_json(e, instance));
      resp.set("Allow", m.allowed);
      return resp;
    }
    if (req.method != "GET" && req.method != "HEAD") check_token(req);
    const Query query(t.query, *m.query);
    return (*m.handler)(req, query, m.params);
  } catch (const ApiError& e) {
    auto resp = problem_response(e.status(), problem_json(e, instance));
    if (e.status() == 401) resp.set("WWW-Authenticate", "Bearer realm=\"wetgran\"");
    if (e.retry_after() > 0) resp.set("Retry-After", std::to_string(e.retry_after()));
    return resp;
  } catch (const ValidationError& e) {
    const bool body = e.field() == "(body)";
    ApiError a(body ? 400 : 422, body ? "malformed-request" : "out-of-range", e.what(), e.field(), e.allowed());
    return problem_response(a.status(), problem_json(a, instance));
  } catch (const StoreError& e) {
    // Nothing was stored. A storage fault starts an episode the store logs once; the rest is a bug or damage.
    if (e.storage_fault())
      Log::debug("store fault on " + req.method + " " + req.target + ": " + e.what());
    else
      Log::error("store error on " + req.method + " " + req.target + ": " + e.what());
    const ApiError a = store_problem(e);
    auto resp = problem_response(a.status(), problem_json(a, instance));
    if (a.status() == 503) resp.set("Retry-After", std::to_string(kStoreRetryAfterSeconds));
    return resp;
  } catch (const std::exception& e) {
    Log::error("internal error on " + req.method + " " + req.target + ": " + e.what());
    // A bug: the details go to the log, not to the client (they may be a library's text).
    ApiError a(500, "internal-error", "internal error (logged by the daemon)");
    return problem_response(500, problem_json(a, instance));
  }
}

// Whether the request goes to a route that runs on the pool. A target that does not parse is answered
// (with its error) on the calling thread.
bool Api::runs_on_pool(const HttpRequest& req) const {
  if (!analysis_pool_) return false;
  try {
    const Target t = parse_target(req.target);
    if (t.segments.empty() || t.segments[0] != "v1") return false;
    const auto m = router_.match(req.method, t.segments);
    return m.handler && m.thread == RouteThread::AnalysisPool;
  } catch (const std::exception&) {
    return false;
  }
}

HttpResponse Api::analysis_busy(const HttpRequest& req) const {
  const ApiError e(503, "analysis-busy",
                   "the analysis pool is full (" + std::to_string(analysis_pool_->admitted()) +
                       " fit and shear-band requests computing or waiting); retry after Retry-After seconds");
  std::string instance = req.target.substr(0, req.target.find('?'));
  try {
    instance = parse_target(req.target).path;
  } catch (const std::exception&) {
  }
  auto resp = problem_response(503, problem_json(e, instance));
  resp.set("Retry-After", std::to_string(kAnalysisRetryAfterSeconds));
  return resp;
}

std::shared_ptr<void> Api::large_response_hold() const {
  if (auto hold = large_responses_->try_acquire()) return hold;
  throw ApiError(503, "responses-busy",
                 "the daemon is already sending " + std::to_string(large_responses_->capacity()) +
                     " exports or acceptance documents, each built from a whole result, to clients that have not "
                     "read them yet; retry after Retry-After seconds")
      .with_retry_after(kLargeResponsesRetryAfterSeconds);
}

// The request and reply move into the job; the job answers through Api::handle, so a request computed on
// the pool gets exactly the response it would get on the calling thread.
void Api::handle_async(HttpRequest request, Reply reply) const {
  if (!runs_on_pool(request)) return reply(handle(request));
  auto shared = std::make_shared<std::pair<HttpRequest, Reply>>(std::move(request), std::move(reply));
  if (!analysis_pool_->try_submit([this, shared] { shared->second(handle(shared->first)); }))
    shared->second(analysis_busy(shared->first));
}

HttpResponse Api::health() const {
  HealthAnswer h;
  h.version = WETGRAN_VERSION;
  h.engine_version = kEngineVersion;
  h.schema_version = Store::kSchemaVersion;
  h.executor = queue_.executor_name();
  h.workers = queue_.slots();
  h.running = queue_.running();
  h.slots_in_use = queue_.slots_in_use();
  h.runs = store_.runs().state_counts();
  h.outcomes_waiting = queue_.outcomes_waiting();
  const FaultEpisode w = store_.write_state();
  h.store = w.failing ? "write-failing" : "ok";
  if (w.failing) {
    h.store_reason = w.reason;
    h.store_failing_since = iso8601(w.since);
    h.store_failed_writes = w.failures;
  }
  const FaultEpisode wf = queue_.worker_fault_state();
  h.worker_start = wf.failing ? "failing" : "ok";
  if (wf.failing) {
    h.worker_reason = wf.reason;
    h.worker_failing_since = iso8601(wf.since);
    h.worker_failed_starts = wf.failures;
  }
  h.uptime_seconds = std::chrono::duration<double>(steady_now() - started_).count();
  h.auth = options_.token ? "bearer" : "none";
  return json_response(200, document::write(h));
}

HttpResponse Api::openapi() const {
  HttpResponse r;
  r.content_type = "application/json";
  r.body = openapi_document();
  return r;
}

}  // namespace wetgran::server
