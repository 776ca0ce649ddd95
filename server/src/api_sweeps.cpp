// Handlers of /v1/sweeps: a grid of runs (phi x eps x shear_rate x L x seeds), reusing existing runs.
#include <cmath>

#include <nlohmann/json.hpp>

#include "api.h"
#include "api_support.h"
#include "clock.h"
#include "log.h"
#include "problem.h"
#include "query.h"
#include "run_queue.h"
#include "store.h"
#include "wetgran/parameters/run_parameters.h"
#include "wetgran/run_spec.h"
#include "wetgran/support/fnv1a.h"

namespace wetgran::server {
namespace {

constexpr std::size_t kMaxListLength = 1000;

// A number or a non-empty list of numbers of the run parameter `key`; absent: its default, or 422 when it
// is required. The values' ranges are checked when each run's spec is read.
std::vector<double> number_list(const nlohmann::json& body, const char* key) {
  const Parameter& p = run_parameter(key);
  const std::string allowed = p.allowed();
  auto it = body.find(key);
  if (it == body.end()) {
    if (p.required())
      throw unprocessable(std::string("sweep needs '") + key + "' (a number or a list of numbers)", key, allowed);
    return {p.default_value.get<double>()};
  }
  if (it->is_number()) return {it->get<double>()};
  if (!it->is_array() || it->empty())
    throw unprocessable(std::string("'") + key + "' must be a number or a non-empty list of numbers", key, allowed);
  if (it->size() > kMaxListLength)
    throw unprocessable(std::string("'") + key + "' lists more than 1000 values", key, "at most 1000 values");
  std::vector<double> out;
  for (std::size_t i = 0; i < it->size(); ++i) {
    const auto& v = (*it)[i];
    const std::string field = std::string(key) + "[" + std::to_string(i) + "]";
    if (!v.is_number()) throw unprocessable(field + " must be a number, got " + v.type_name(), field, allowed);
    out.push_back(v.get<double>());
  }
  return out;
}

std::vector<std::uint64_t> seed_list(const nlohmann::json& body) {
  auto it = body.find("seeds");
  constexpr const char* allowed = "a count N in [1, 10000] (seeds 1..N) or a list of integers [0, 2^53]";
  if (it == body.end()) return {1};
  std::vector<std::uint64_t> out;
  if (it->is_number_integer()) {
    const long long n = it->is_number_unsigned() && it->get<unsigned long long>() > 10000 ? 10001 : it->get<long long>();
    if (n < 1 || n > 10000) throw unprocessable("seeds = " + it->dump() + " is out of range", "seeds", allowed);
    for (long long s = 1; s <= n; ++s) out.push_back(static_cast<std::uint64_t>(s));
    return out;
  }
  if (!it->is_array() || it->empty()) throw unprocessable("seeds must be a count or a non-empty list", "seeds", allowed);
  if (it->size() > 10000) throw unprocessable("seeds lists more than 10000 values", "seeds", allowed);
  for (std::size_t i = 0; i < it->size(); ++i) {
    const auto& v = (*it)[i];
    const std::string field = "seeds[" + std::to_string(i) + "]";
    if (!v.is_number_integer() || (!v.is_number_unsigned() && v.get<long long>() < 0))
      throw unprocessable(field + " must be a non-negative integer", field, allowed);
    out.push_back(v.get<std::uint64_t>());
  }
  return out;
}

nlohmann::json sweep_json(const SweepRow& s) {
  nlohmann::json j;
  j["id"] = s.id;
  j["created_at"] = iso8601(s.created_at);
  j["request"] = s.request;
  j["counts"] = s.counts;
  j["total"] = s.total;
  const int pending = s.counts.count("queued") ? s.counts.at("queued") + s.counts.at("running") : 0;
  j["finished"] = pending == 0;
  j["idempotency_key"] = s.idempotency_key ? nlohmann::json(*s.idempotency_key) : nlohmann::json(nullptr);
  return j;
}

}  // namespace

HttpResponse Api::submit_sweep(const HttpRequest& req) const {
  nlohmann::json body = parse_json_object(req);
  std::optional<std::string> key;
  if (auto k = req.header("idempotency-key")) {
    bool ok = !k->empty() && k->size() <= 200;
    for (char c : *k) ok = ok && c >= 0x21 && c <= 0x7e;
    if (!ok)
      throw bad_request("malformed Idempotency-Key", "Idempotency-Key", "1 to 200 visible ASCII characters");
    key = std::string(*k);
  }
  const nlohmann::json request = body;  // as posted
  const int priority = take_priority(body);
  if (body.contains("seed"))
    throw unprocessable("a sweep takes 'seeds' (a count or a list), not 'seed'", "seed", "seeds: N or [s1, s2, ...]");
  const auto phis = number_list(body, "phi");
  const auto epss = number_list(body, "eps");
  const auto rates = number_list(body, "shear_rate");
  const auto Ls = number_list(body, "L");
  const auto seeds = seed_list(body);
  for (const char* k : {"phi", "eps", "shear_rate", "L", "seeds"}) body.erase(k);
  const double grid = static_cast<double>(phis.size()) * static_cast<double>(epss.size()) *
                      static_cast<double>(rates.size()) * static_cast<double>(Ls.size()) *
                      static_cast<double>(seeds.size());
  admit_sweep_size(grid, options_.admission);  // before the grid is expanded

  SweepRequest sreq;
  sreq.request = request;
  sreq.priority = priority;
  sreq.idempotency_key = key;
  sreq.request_hash = support::fnv1a_hex(request.dump());
  sreq.specs.reserve(static_cast<std::size_t>(grid));
  for (double phi : phis)
    for (double eps : epss)
      for (double rate : rates)
        for (double L : Ls)
          for (auto seed : seeds) {
            nlohmann::json j = body;
            j["phi"] = phi;
            j["eps"] = eps;
            j["shear_rate"] = rate;
            j["L"] = L;
            j["seed"] = seed;
            sreq.specs.push_back(run_spec_from_json(j));
          }
  admit_sweep(sreq.specs, options_.admission);
  const SweepOutcome out = store_.create_sweep(sreq);
  if (out.status == SweepStatus::KeyReused)
    throw unprocessable("Idempotency-Key '" + *key + "' was used for a different request (sweep " + out.sweep.id + ")",
                        "Idempotency-Key", "a new key for a new request");
  nlohmann::json j = sweep_json(out.sweep);
  nlohmann::json runs = nlohmann::json::array();
  int created = 0, deduplicated = 0;
  for (const auto& r : out.runs) {
    auto rj = run_record_json(r.run, queue_.live(r.run.id));
    rj["deduplicated"] = r.kind != SubmitKind::Created;
    if (r.kind == SubmitKind::Requeued) rj["requeued"] = true;
    (r.kind == SubmitKind::Created ? created : deduplicated)++;
    runs.push_back(std::move(rj));
  }
  j["runs"] = std::move(runs);
  HttpResponse resp;
  if (out.status == SweepStatus::Replayed) {
    j["idempotent_replay"] = true;
    resp = json_response(202, j);
    resp.set("Idempotent-Replayed", "true");
    Log::info("sweep " + out.sweep.id + " replayed for Idempotency-Key " + *key);
  } else {
    j["idempotent_replay"] = false;
    j["created_runs"] = created;
    j["deduplicated_runs"] = deduplicated;
    resp = json_response(202, j);
    Log::info("sweep " + out.sweep.id + " created: " + std::to_string(out.runs.size()) + " runs (" +
              std::to_string(created) + " new, " + std::to_string(deduplicated) + " existing)");
    queue_.notify();
  }
  resp.set("Location", "/v1/sweeps/" + out.sweep.id);
  return resp;
}

HttpResponse Api::list_sweeps(const Query& q) const {
  const int limit = static_cast<int>(q.integer("limit", 1, 1000, "integer [1, 1000]").value_or(100));
  auto rows = store_.list_sweeps(parse_cursor(q.text("cursor")), limit + 1);
  const bool more = static_cast<int>(rows.size()) > limit;
  if (more) rows.resize(static_cast<std::size_t>(limit));
  nlohmann::json list = nlohmann::json::array();
  for (const auto& s : rows) list.push_back(sweep_json(s));
  nlohmann::json j;
  j["sweeps"] = std::move(list);
  j["next_cursor"] = more ? nlohmann::json(std::to_string(rows.back().seq)) : nlohmann::json(nullptr);
  return json_response(200, j);
}

HttpResponse Api::get_sweep(const Query& q, const std::string& id) const {
  const bool with_runs = q.boolean("runs").value_or(true);
  auto s = store_.get_sweep(id);
  if (!s) throw not_found("no sweep with id '" + id + "'", "id", "the id of an existing sweep");
  nlohmann::json j = sweep_json(*s);
  double progress_sum = 0;
  nlohmann::json runs = nlohmann::json::array();
  RunFilter f;
  f.sweep = s->id;
  for (const auto& r : store_.list_runs(f, 0, 1 << 30)) {
    auto rj = run_record_json(r, queue_.live(r.id));
    // finished runs (done, failed, cancelled) count fully, running ones by their progress
    progress_sum += (r.state == RunState::Queued || r.state == RunState::Running) ? rj["progress"].get<double>() : 1.0;
    if (with_runs) runs.push_back(std::move(rj));
  }
  j["progress"] = s->total > 0 ? progress_sum / s->total : 1.0;
  if (with_runs) j["runs"] = std::move(runs);
  return json_response(200, j);
}

}  // namespace wetgran::server
