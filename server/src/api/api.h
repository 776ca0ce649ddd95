// The HTTP API of wgserverd (docs/api.md, server/openapi/openapi.json): a function from
// request to response, with no sockets. Domain errors become RFC 9457 problem+json here, at the edge.
// The analysis routes (/v1/fits, /v1/shear-bands) are computed on an AnalysisPool when the Api has one,
// so that a slow fit does not hold the thread that reads requests.
#pragma once

#include <chrono>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "exec/admission.h"
#include "http/http_message.h"
#include "api/large_responses.h"
#include "http/router.h"
#include "http/static_files.h"

namespace wetgran::server {

class Store;
class RunQueue;
struct AnalysisCaches;
class AnalysisPool;

// Retry-After of the 503 "analysis-busy" answer when the AnalysisPool is full.
inline constexpr int kAnalysisRetryAfterSeconds = 1;

struct ApiOptions {
  std::optional<std::string> token;  // bearer token required on mutating requests, if set
  std::filesystem::path web_root;    // static files; empty: none
  std::size_t max_body_bytes = 1 << 20;
  AdmissionLimits admission;
  std::size_t max_large_responses = kDefaultMaxLargeResponses;  // large_responses.h
};

class Api {
 public:
  // analysis_pool: where the analysis routes run; its jobs use the Api, so it is shut down before the Api
  // goes. Null: they run on the calling thread.
  Api(Store& store, RunQueue& queue, ApiOptions options, AnalysisPool* analysis_pool = nullptr);
  ~Api();

  // Never throws: every failure is a response. Computes every route on the calling thread.
  HttpResponse handle(const HttpRequest& request) const;

  // The same response, given to `reply` exactly once: on the calling thread, or for an analysis route
  // (when the Api has a pool) on a pool thread; a full pool is answered at once with 503 "analysis-busy".
  // `reply` must not throw.
  using Reply = std::function<void(HttpResponse)>;
  void handle_async(HttpRequest request, Reply reply) const;

  const Router& router() const { return router_; }
  const ApiOptions& options() const { return options_; }

 private:
  // runs (api_runs.cpp)
  HttpResponse submit_run(const HttpRequest& req) const;
  HttpResponse list_runs(const Query& q) const;
  HttpResponse get_run(const std::string& id) const;
  HttpResponse get_result(const HttpRequest& req, const std::string& id, bool frame) const;
  HttpResponse cancel_run(const std::string& id) const;
  HttpResponse retry_run(const std::string& id) const;
  HttpResponse extend_run(const HttpRequest& req, const std::string& id) const;  // api_extend.cpp
  // sweeps (api_sweeps.cpp)
  HttpResponse submit_sweep(const HttpRequest& req) const;
  HttpResponse list_sweeps(const Query& q) const;
  HttpResponse get_sweep(const Query& q, const std::string& id) const;
  // The sweep's queued and running runs cancelled (DELETE), or its failed and cancelled runs queued again
  // (POST .../retry); the other runs are left as they are.
  HttpResponse cancel_sweep(const std::string& id) const;
  HttpResponse retry_sweep(const std::string& id) const;
  // studies (api_studies.cpp): DELETE ends a running study and cancels its queued and running runs that no
  // sweep or other study has
  HttpResponse submit_study(const HttpRequest& req) const;
  HttpResponse submit_critical_study(const nlohmann::json& body) const;
  HttpResponse list_studies(const Query& q) const;
  HttpResponse get_study(const std::string& id) const;
  HttpResponse cancel_study(const std::string& id) const;
  // analysis (api_analysis.cpp)
  HttpResponse fits(const Query& q) const;
  HttpResponse shear_bands(const Query& q) const;
  HttpResponse acceptance(const Query& q, const std::string& id) const;  // api_acceptance.cpp
  // the cosine protocol's analysis (api_critical.cpp)
  HttpResponse critical_forces(const Query& q) const;
  HttpResponse universality(const Query& q) const;
  // the stress protocol's flow curve (api_stress.cpp)
  HttpResponse stress_flow(const Query& q) const;
  // the tidy table of done runs (api_export.cpp)
  HttpResponse export_rows(const Query& q) const;
  HttpResponse export_columns_document(const Query& q) const;
  // service (api.cpp)
  HttpResponse health() const;
  HttpResponse openapi() const;
  void check_token(const HttpRequest& req) const;
  bool runs_on_pool(const HttpRequest& req) const;
  HttpResponse analysis_busy(const HttpRequest& req) const;
  // A hold on the pool of large responses (large_responses.h), or throws 503 "responses-busy".
  std::shared_ptr<void> large_response_hold() const;

  Store& store_;
  RunQueue& queue_;
  ApiOptions options_;
  StaticFiles static_;
  Router router_;
  std::chrono::steady_clock::time_point started_;
  std::unique_ptr<AnalysisCaches> caches_;
  AnalysisPool* analysis_pool_;
  std::unique_ptr<LargeResponses> large_responses_;
};

}  // namespace wetgran::server
