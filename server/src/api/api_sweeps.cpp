// Handlers of /v1/sweeps: a grid of runs (the protocol's grid parameters, sweep_grid.h, x seeds), reusing
// existing runs; progress; cancel and retry of the whole sweep. A `preset` (protocol_presets.h) is expanded
// per run, at the run's L; the sweep's request, as posted, keeps its name.
#include <algorithm>
#include <cmath>
#include <functional>

#include <nlohmann/json.hpp>

#include "api/api.h"
#include "api/api_support.h"
#include "daemon/clock.h"
#include "daemon/log.h"
#include "http/problem.h"
#include "http/query.h"
#include "exec/run_queue.h"
#include "store/store.h"
#include "wetgran/parameters/protocol_presets.h"
#include "wetgran/parameters/run_parameters.h"
#include "wetgran/run/run_spec.h"
#include "wetgran/support/fnv1a.h"
#include "wetgran/sweep_grid.h"

namespace wetgran::server {
namespace {

constexpr std::size_t kMaxListLength = 1000;

// One grid parameter of a sweep and its values; no values: absent and not required, the runs take its default.
// `listed`: the values were given as a list, so an error in one of them names the element ("phi[1]").
struct GridAxis {
  std::string name;
  std::vector<nlohmann::json> values;
  bool listed = false;
};

// A value or a non-empty list of values of the run parameter `key` (numbers, or the words the parameter
// accepts: "none" of force_start); absent: no values, or 422 when it is required. The values' ranges are
// checked when each run's spec is read.
GridAxis grid_axis(const nlohmann::json& body, const std::string& key) {
  const Parameter& p = run_parameter(key);
  const std::string allowed = p.allowed();
  const std::string kind = p.words.empty() ? "a number" : "a number or \"" + p.words.front() + "\"";
  const auto element = [&](const nlohmann::json& v, const std::string& field) {
    const bool word = v.is_string() && std::find(p.words.begin(), p.words.end(), v.get<std::string>()) != p.words.end();
    if (!v.is_number() && !word) throw unprocessable(field + " must be " + kind + ", got " + v.dump(), field, allowed);
    return v;
  };
  GridAxis axis{key, {}};
  auto it = body.find(key);
  if (it == body.end()) {
    if (p.required()) throw unprocessable("sweep needs '" + key + "' (" + kind + " or a list of them)", key, allowed);
    return axis;
  }
  if (!it->is_array()) {
    axis.values.push_back(element(*it, key));
    return axis;
  }
  if (it->empty()) throw unprocessable("'" + key + "' must be " + kind + " or a non-empty list of them", key, allowed);
  if (it->size() > kMaxListLength)
    throw unprocessable("'" + key + "' lists more than 1000 values", key, "at most 1000 values");
  axis.listed = true;
  for (std::size_t i = 0; i < it->size(); ++i)
    axis.values.push_back(element((*it)[i], key + "[" + std::to_string(i) + "]"));
  return axis;
}

// The grid parameters of other protocols are refused as lists by name; as single values they are left to
// the run's reader, which refuses them (or, for shear_rate 0 in a cosine run, drops them).
void refuse_other_grids(const nlohmann::json& body, Protocol protocol) {
  const auto& own = sweep_grid_parameters(protocol);
  std::string names;
  for (const auto& n : own) names += (names.empty() ? "" : ", ") + n;
  for (const auto& name : sweep_grid_parameters_all()) {
    if (std::find(own.begin(), own.end(), name) != own.end()) continue;
    auto it = body.find(name);
    if (it != body.end() && it->is_array())
      throw unprocessable("'" + name + "' is not a grid parameter of a " + to_string(protocol) + " sweep (not a "
                              "parameter of protocol " + to_string(protocol) + ")",
                          name, std::string("the grid parameters ") + names);
  }
}

// The field an error of one grid run names: a listed grid parameter by its element ("phi[1]"), so the user
// sees which value of the list is refused; any other field as the run's reader named it.
std::string grid_field(const std::string& field, const std::vector<GridAxis>& axes, const std::vector<std::size_t>& at) {
  for (std::size_t k = 0; k < axes.size(); ++k)
    if (axes[k].listed && axes[k].name == field) return field + "[" + std::to_string(at[k]) + "]";
  return field;
}

// "phi=0.7, eps=0.05, shear_rate=0.1, L=8, seed=1": one run of the grid, for error texts.
std::string grid_point_text(const nlohmann::json& run, const std::vector<GridAxis>& axes) {
  std::string out;
  for (const auto& a : axes)
    if (run.contains(a.name)) out += (out.empty() ? "" : ", ") + a.name + "=" + run[a.name].dump();
  return out + (out.empty() ? "" : ", ") + "seed=" + run["seed"].dump();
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

// The request's Idempotency-Key header, if any: 1 to 200 visible ASCII characters.
std::optional<std::string> idempotency_key(const HttpRequest& req) {
  auto k = req.header("idempotency-key");
  if (!k) return std::nullopt;
  bool ok = !k->empty() && k->size() <= 200;
  for (char c : *k) ok = ok && c >= 0x21 && c <= 0x7e;
  if (!ok) throw bad_request("malformed Idempotency-Key", "Idempotency-Key", "1 to 200 visible ASCII characters");
  return std::string(*k);
}

// The runs of the grid: the product of the axes (the first varies slowest), then the seeds, each read from
// `body` (the sweep's other fields) with its grid values; an error names the grid run and its listed element.
std::vector<RunSpec> grid_specs(const nlohmann::json& body, const std::vector<GridAxis>& axes,
                                const std::vector<std::uint64_t>& seeds, std::size_t grid) {
  std::vector<RunSpec> specs;
  specs.reserve(grid);
  std::vector<std::size_t> at(axes.size(), 0);
  for (bool more = true; more;) {
    nlohmann::json point = body;
    for (std::size_t k = 0; k < axes.size(); ++k)
      if (!axes[k].values.empty()) point[axes[k].name] = axes[k].values[at[k]];
    for (auto seed : seeds) {
      nlohmann::json j = point;
      j["seed"] = seed;
      try {
        specs.push_back(run_spec_from_json(j));
      } catch (const ValidationError& e) {
        throw ValidationError(grid_field(e.field(), axes, at),
                              e.detail() + "; grid run " + std::to_string(specs.size()) + " (" +
                                  grid_point_text(j, axes) + ")",
                              e.allowed());
      }
    }
    more = false;
    for (std::size_t k = axes.size(); k-- > 0 && !more;) {
      if (++at[k] < std::max<std::size_t>(1, axes[k].values.size())) more = true;
      else at[k] = 0;
    }
  }
  return specs;
}

// The 202 answer to a sweep submitted (created, reused or replayed), its runs each marked deduplicated or not;
// the queue hears of new runs.
HttpResponse sweep_response(const SweepOutcome& out, const std::optional<std::string>& key, RunQueue& queue) {
  nlohmann::json j = sweep_json(out.sweep);
  nlohmann::json runs = nlohmann::json::array();
  int created = 0, deduplicated = 0;
  for (const auto& r : out.runs) {
    auto rj = run_record_json(r.run, queue.live(r.run.id));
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
    j["reused_sweep"] = out.status == SweepStatus::Reused;
    j["created_runs"] = created;
    j["deduplicated_runs"] = deduplicated;
    resp = json_response(202, j);
    Log::info("sweep " + out.sweep.id + (out.status == SweepStatus::Reused ? " submitted again: " : " created: ") +
              std::to_string(out.runs.size()) + " runs (" + std::to_string(created) + " new, " +
              std::to_string(deduplicated) + " existing)");
    queue.notify();
  }
  resp.set("Location", "/v1/sweeps/" + out.sweep.id);
  return resp;
}

}  // namespace

HttpResponse Api::submit_sweep(const HttpRequest& req) const {
  nlohmann::json body = parse_json_object(req);
  const std::optional<std::string> key = idempotency_key(req);
  const nlohmann::json request = body;  // as posted
  const int priority = take_priority(body);
  if (body.contains("seed"))
    throw unprocessable("a sweep takes 'seeds' (a count or a list), not 'seed'", "seed", "seeds: N or [s1, s2, ...]");
  const Protocol protocol = protocol_from_string(run_parameter("protocol").take(body).get<std::string>());
  refuse_other_grids(body, protocol);
  requested_preset(body);  // refused once for the sweep, not per grid run; each run's reader expands it at its L
  std::vector<GridAxis> axes;
  for (const auto& name : sweep_grid_parameters(protocol)) axes.push_back(grid_axis(body, name));
  const auto seeds = seed_list(body);
  double grid = static_cast<double>(seeds.size());
  for (const auto& a : axes) {
    grid *= static_cast<double>(std::max<std::size_t>(1, a.values.size()));
    body.erase(a.name);
  }
  body.erase("seeds");
  admit_sweep_size(grid, options_.admission);  // before the grid is expanded

  SweepRequest sreq;
  sreq.request = request;
  sreq.priority = priority;
  sreq.idempotency_key = key;
  sreq.request_hash = support::fnv1a_hex(request.dump());
  sreq.specs = grid_specs(body, axes, seeds, static_cast<std::size_t>(grid));
  admit_sweep(sreq.specs, options_.admission);
  const SweepOutcome out = store_.sweeps().create_sweep(sreq);
  if (out.status == SweepStatus::KeyReused)
    throw unprocessable("Idempotency-Key '" + *key + "' was used for a different request (sweep " + out.sweep.id + ")",
                        "Idempotency-Key", "a new key for a new request");
  return sweep_response(out, key, queue_);
}

HttpResponse Api::list_sweeps(const Query& q) const {
  const int limit = static_cast<int>(q.integer("limit", 1, 1000, "integer [1, 1000]").value_or(100));
  auto rows = store_.sweeps().list_sweeps(parse_cursor(q.text("cursor")), limit + 1);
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
  auto s = store_.sweeps().get_sweep(id);
  if (!s) throw not_found("no sweep with id '" + id + "'", "id", "the id of an existing sweep");
  nlohmann::json j = sweep_json(*s);
  double progress_sum = 0;
  nlohmann::json runs = nlohmann::json::array();
  RunFilter f;
  f.sweep = s->id;
  for (const auto& r : store_.runs().list_runs(f, 0, 1 << 30)) {
    auto rj = run_record_json(r, queue_.live(r.id));
    // finished runs (done, failed, cancelled) count fully, running ones by their progress
    progress_sum += (r.state == RunState::Queued || r.state == RunState::Running) ? rj["progress"].get<double>() : 1.0;
    if (with_runs) runs.push_back(std::move(rj));
  }
  j["progress"] = s->total > 0 ? progress_sum / s->total : 1.0;
  if (with_runs) j["runs"] = std::move(runs);
  return json_response(200, j);
}

namespace {

// What a sweep-wide action did: the runs it changed and how many of the sweep's runs it left as they were.
struct SweepChange {
  std::string sweep;
  std::vector<std::string> changed;
  int unchanged = 0;

  nlohmann::json to_json(const char* action) const {
    return {{"id", sweep}, {"action", action}, {"changed", changed.size()}, {"unchanged", unchanged}, {"runs", changed}};
  }
};

// Applies `change` to each run of sweep `id` in one of `states`, in submission order; `change` is false when
// the run had left that state meanwhile (then it counts as unchanged). 404 for an unknown sweep.
SweepChange change_sweep_runs(Store& store, const std::string& id, std::initializer_list<RunState> states,
                              const std::function<bool(const std::string&)>& change) {
  const auto s = store.sweeps().get_sweep(id);
  if (!s) throw not_found("no sweep with id '" + id + "'", "id", "the id of an existing sweep");
  SweepChange out;
  out.sweep = s->id;
  RunFilter f;
  f.sweep = s->id;
  for (const auto& r : store.runs().list_runs(f, 0, 1 << 30)) {
    if (std::find(states.begin(), states.end(), r.state) != states.end() && change(r.id)) out.changed.push_back(r.id);
    else ++out.unchanged;
  }
  return out;
}

}  // namespace

HttpResponse Api::cancel_sweep(const std::string& id) const {
  const SweepChange c = change_sweep_runs(store_, id, {RunState::Queued, RunState::Running}, [&](const std::string& run) {
    const auto out = store_.runs().cancel(run);
    if (out.status != Transition::Ok) return false;
    if (out.previous == RunState::Running) queue_.stop_run(run);
    return true;
  });
  Log::info("sweep " + c.sweep + ": " + std::to_string(c.changed.size()) + " runs cancelled");
  return json_response(200, c.to_json("cancel"));
}

HttpResponse Api::retry_sweep(const std::string& id) const {
  const SweepChange c = change_sweep_runs(store_, id, {RunState::Failed, RunState::Cancelled},
                                          [&](const std::string& run) { return store_.runs().retry(run).status == Transition::Ok; });
  if (!c.changed.empty()) queue_.notify();
  Log::info("sweep " + c.sweep + ": " + std::to_string(c.changed.size()) + " runs queued again (retry)");
  auto resp = json_response(202, c.to_json("retry"));
  resp.set("Location", "/v1/sweeps/" + c.sweep);
  return resp;
}

}  // namespace wetgran::server
