#include "wetgran/analysis/digest.h"
#include "wetgran/analysis/stress_flow_curve.h"

#include <array>
#include <cstddef>
#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>

#include "analysis/document_fields.h"
#include "analysis/json_read.h"
#include "wetgran/analysis/cosine_digest.h"
#include "wetgran/units.h"

namespace wetgran::analysis {

namespace jr = json_read;
using nlohmann::json;

namespace {

inline constexpr int kDigestVersion = 1;
inline constexpr char kShearProtocol[] = "shear";

std::string index_path(const std::string& array, std::size_t i) { return array + "[" + std::to_string(i) + "]"; }

std::array<double, units::kStripes> read_profile(const json& parent, const std::string& path) {
  const auto& v = jr::array(parent, "v_y", path);
  const std::string where = jr::join(path, "v_y");
  if (v.size() != static_cast<std::size_t>(units::kStripes))
    throw ValidationError(
        where, "must have " + std::to_string(units::kStripes) + " stripes, got " + std::to_string(v.size()), "");
  std::array<double, units::kStripes> out{};
  for (std::size_t k = 0; k < out.size(); ++k) {
    if (!v[k].is_number())
      throw ValidationError(index_path(where, k), "must be a number, got " + std::string(v[k].type_name()), "");
    out[k] = v[k].get<double>();
  }
  return out;
}

// The profile and the stress one snapshot contributes under the options; null profile = skip it.
struct SnapshotView {
  const json* stress = nullptr;
  std::string stress_path;
  std::array<double, units::kStripes> v_y{};
  bool skip = false;
  bool has_window = false;  // window mode: the snapshot has a window member
};

SnapshotView view_snapshot(const json& s, const std::string& path, const FilterOptions& opt) {
  SnapshotView view;
  if (opt.use_window) {
    if (!s.is_object()) throw ValidationError(path, "must be an object, got " + std::string(s.type_name()), "");
    // The first of several snapshots has no window (docs/result-format.md), and a window can be empty (no
    // step since the previous snapshot): nothing to filter or average. A run with no window at all is an
    // error in digest_run.
    if (!s.contains("window")) {
      view.skip = true;
      return view;
    }
    const auto& w = jr::object(s, "window", path);
    const std::string wpath = jr::join(path, "window");
    view.has_window = true;
    if (w.contains("steps") && jr::integer<std::int64_t>(w, "steps", wpath) == 0) {
      view.skip = true;
      return view;
    }
    view.stress = &jr::object(w, "stress", wpath);
    view.stress_path = jr::join(wpath, "stress");
    view.v_y = read_profile(w, wpath);
  } else {
    if (!s.is_object() || !s.contains("stripes"))
      throw ValidationError(jr::join(path, "stripes"),
                            "is missing: the uniform-shear filter needs stripe profiles (run with profiles on)", "");
    view.stress = &jr::object(s, "stress", path);
    view.stress_path = jr::join(path, "stress");
    view.v_y = read_profile(jr::object(s, "stripes", path), jr::join(path, "stripes"));
  }
  return view;
}

// The verdict on one snapshot; `view` receives the profile and stress it was judged by.
SnapshotVerdict judge_snapshot(const json& s, const std::string& path, double shear_rate, double L,
                               const FilterOptions& opt, SnapshotView& view) {
  view = view_snapshot(s, path, opt);
  SnapshotVerdict v;
  if (view.skip) return v;
  v.judged = true;
  v.v_y = view.v_y;
  v.deviation = stripe_deviations(view.v_y, shear_rate, L, opt.mode);
  v.max_deviation = profile_deviation(view.v_y, shear_rate, L, opt.mode);
  v.accepted = v.max_deviation <= opt.threshold;
  return v;
}

// Shear fits never take cosine runs (critical_force.h analyses them). A result without params.protocol is a
// shear result (written before the protocol existed).
void require_shear_protocol(const json& params) {
  if (!params.contains("protocol")) return;
  const std::string protocol = jr::string(params, "protocol", "params");
  if (protocol == kCosineProtocol)
    throw ValidationError("params.protocol", "cosine runs are analysed by the critical-force analysis", "");
  if (protocol == kStressProtocol)
    throw ValidationError("params.protocol", "stress runs are analysed by the stress flow curve (wgsim fit --stress)",
                          "");
  if (protocol != kShearProtocol)
    throw ValidationError("params.protocol", "must be \"shear\", \"cosine\" or \"stress\", got \"" + protocol + "\"",
                          "\"shear\", \"cosine\", \"stress\"");
}

// A run without any window average cannot be judged on window-averaged profiles.
[[noreturn]] void throw_no_windows(std::size_t snapshots) {
  throw ValidationError(jr::join(index_path("snapshots", snapshots - 1), "window"),
                        "is missing: window-averaged filtering needs a run with window averages on", "");
}

// The named mean field of a component; const or not with the digest.
template <class Digest>
auto& mean_of(Digest& d, Component c) {
  switch (c) {
    case Component::xx:
      return d.mean_xx;
    case Component::xy:
      return d.mean_xy;
    case Component::yx:
      return d.mean_yx;
    case Component::yy:
      return d.mean_yy;
  }
  return d.mean_xy;  // unreachable
}

}  // namespace

const char* to_string(Component c) {
  switch (c) {
    case Component::xx:
      return "xx";
    case Component::xy:
      return "xy";
    case Component::yx:
      return "yx";
    case Component::yy:
      return "yy";
  }
  return "?";
}

double RunDigest::rejected_fraction() const {
  return snapshots() > 0 ? static_cast<double>(rejected) / snapshots() : 0.0;
}

double RunDigest::stress_mean(Component c) const { return mean_of(*this, c); }

RunDigest digest_run(const json& result, const FilterOptions& opt, std::string id) {
  validate(opt);
  RunDigest d;
  d.id = std::move(id);
  d.filter = opt;
  d.status = jr::string(result, "status", "");
  if (result.contains("error") && result["error"].is_string()) d.error = result["error"].get<std::string>();

  const auto& params = jr::object(result, "params", "");
  require_shear_protocol(params);
  d.phi = jr::number(params, "phi", "params");
  d.eps = jr::number(params, "eps", "params");
  d.shear_rate = jr::number(params, "shear_rate", "params");
  d.L = jr::number(params, "L", "params");
  if (!jr::member(params, "seed", "params").is_number_unsigned())
    throw ValidationError("params.seed", "must be a non-negative integer", "");
  d.seed = params["seed"].get<std::uint64_t>();
  {
    // What is not protocol: the point and seed (kept above), guards, what is recorded, the thread count (the
    // same statistics on any count), and params.protocol itself (always "shear" here, absent from older results
    // of the same physics).
    static const std::set<std::string> kNotProtocol = {"phi",          "eps",         "L",        "shear_rate",
                                                       "seed",         "energy_tol",  "skin",     "frame",
                                                       "profiles",     "fine_stripes", "window",  "max_overlap",
                                                       "protocol",     "threads"};
    json proto = json::object();
    for (const auto& [k, v] : params.items())
      if (!kNotProtocol.count(k)) proto[k] = v;
    d.protocol = proto.dump();  // keys sorted: canonical
  }
  if (result.contains("engine_version") && result["engine_version"].is_string())
    d.engine_version = result["engine_version"].get<std::string>();
  if (result.contains("cpu_seconds") && result["cpu_seconds"].is_number())
    d.cpu_seconds = result["cpu_seconds"].get<double>();
  if (!d.ok()) return d;  // counted as failed by the fits; its snapshots (if any) are not trusted

  d.N = jr::integer<int>(result, "N", "");
  d.n_a = jr::number(result, "n_a", "");
  d.phi_actual = jr::number(result, "phi_actual", "");
  d.cpu_seconds = jr::number(result, "cpu_seconds", "");
  d.nu_measured = jr::number(jr::object(result, "summary", ""), "nu_measured", "summary");

  const auto& snapshots = jr::array(result, "snapshots", "");
  std::array<double, 4> sum{};
  std::size_t windows = 0;
  for (std::size_t i = 0; i < snapshots.size(); ++i) {
    const std::string path = index_path("snapshots", i);
    SnapshotView view;
    const SnapshotVerdict verdict = judge_snapshot(snapshots[i], path, d.shear_rate, d.L, opt, view);
    windows += view.has_window;
    if (!verdict.judged) continue;
    if (!verdict.accepted) {
      ++d.rejected;
      continue;
    }
    ++d.accepted;
    for (Component c : kComponents)
      sum[static_cast<int>(c)] += jr::number(*view.stress, to_string(c), view.stress_path);
  }
  if (opt.use_window && windows == 0 && !snapshots.empty()) throw_no_windows(snapshots.size());
  if (d.accepted > 0)
    for (Component c : kComponents) mean_of(d, c) = sum[static_cast<int>(c)] / d.accepted;
  return d;
}

std::vector<SnapshotVerdict> snapshot_verdicts(const json& result, const FilterOptions& opt) {
  validate(opt);
  const auto& params = jr::object(result, "params", "");
  require_shear_protocol(params);
  const double shear_rate = jr::number(params, "shear_rate", "params");
  const double L = jr::number(params, "L", "params");
  const auto& snapshots = jr::array(result, "snapshots", "");
  std::vector<SnapshotVerdict> out;
  out.reserve(snapshots.size());
  std::size_t windows = 0;
  for (std::size_t i = 0; i < snapshots.size(); ++i) {
    const std::string path = index_path("snapshots", i);
    SnapshotView view;
    SnapshotVerdict v = judge_snapshot(snapshots[i], path, shear_rate, L, opt, view);
    windows += view.has_window;
    v.strain = jr::number(snapshots[i], "strain", path);
    out.push_back(v);
  }
  if (opt.use_window && windows == 0 && !snapshots.empty()) throw_no_windows(snapshots.size());
  return out;
}

void require_filter(const std::vector<RunDigest>& runs, const FilterOptions& opt, const char* caller) {
  for (const auto& d : runs)
    if (!(d.filter == opt))
      throw std::invalid_argument(std::string(caller) + ": run " + d.id + " was digested with filter " +
                                  to_json(d.filter).dump() + " but " + to_json(opt).dump() +
                                  " is asked for; digest it again");
}

namespace {

// "mean": the mean stress of the accepted snapshots per component, null without any.
document::Field<RunDigest> mean_field() {
  using D = RunDigest;
  return document::custom<D>(
      "mean", "mean stress of the accepted snapshots per component (xx, xy, yx, yy); null without any",
      [] {
        json properties = json::object();
        for (Component c : kComponents)
          properties[to_string(c)] = document::detail::describe(document::detail::nullable({{"type", "number"}}),
                                                               "", units::kStressUnit);
        return json{{"type", "object"}, {"properties", properties}};
      },
      [](const D& d) {
        json mean = json::object();
        for (Component c : kComponents) mean[to_string(c)] = d.accepted > 0 ? json(d.stress_mean(c)) : json(nullptr);
        return mean;
      },
      [](D& d, const json& j, const std::string& path) {
        const json& mean = document::detail::object(j, "mean", path);
        if (d.accepted > 0)
          for (Component c : kComponents) mean_of(d, c) = jr::number(mean, to_string(c), jr::join(path, "mean"));
      });
}

// "protocol": the engine options that change the physics, as an object; left out when unknown.
document::Field<RunDigest> protocol_field() {
  using D = RunDigest;
  return document::if_present(
      document::custom<D>(
          "protocol", "the engine options besides phi, eps, L, shear rate and seed that change the physics",
          [] { return json{{"type", "object"}}; }, [](const D& d) { return json::parse(d.protocol); },
          [](D& d, const json& j, const std::string& path) {
            d.protocol = document::detail::object(j, "protocol", path).dump();
          }),
      [](const D& d) { return !d.protocol.empty(); });
}

}  // namespace

const document::Table<RunDigest>& document_table(document::Tag<RunDigest>) {
  using D = RunDigest;
  using document::field;
  const auto unless_empty = [](std::string D::*member) {
    return std::function<bool(const D&)>([member](const D& d) { return !(d.*member).empty(); });
  };
  static const document::Table<D> t{
      "",
      "one shear run reduced for the flow-curve fits (docs/analysis.md)",
      {document::constant<D>("digest_version", kDigestVersion, "version of this document's form"),
       field("id", &D::id, "", "run id (daemon) or file name (wgsim fit)"),
       field("status", &D::status, "", "the result's status; only ok digests enter fits"),
       document::if_present(field("error", &D::error, "", "the result's reason, when not ok"),
                            unless_empty(&D::error)),
       field("phi", &D::phi, "", "target packing fraction"),
       field("eps", &D::eps, units::kEnergyUnit, "rupture energy"),
       field("L", &D::L, units::kLengthUnit, "box size"),
       field("shear_rate", &D::shear_rate, units::kShearRateUnit, "the run's shear rate"),
       field("seed", &D::seed, "", "the run's seed"),
       field("N", &D::N, "", "disks"),
       field("n_a", &D::n_a, units::kNumberDensityUnit, "number density"),
       field("phi_actual", &D::phi_actual, "", "the packing fraction reached"),
       field("cpu_seconds", &D::cpu_seconds, units::kCpuTimeUnit, "CPU time of the whole run"),
       field("accepted", &D::accepted, "", "snapshots the filter accepted"),
       field("rejected", &D::rejected, "", "snapshots the filter rejected"),
       mean_field(),
       field("nu_measured", &D::nu_measured, units::kRuptureRateUnit, "summary.nu_measured of the run"),
       document_fields::filter(&D::filter),
       protocol_field(),
       document::if_present(field("engine_version", &D::engine_version, "", "the result's engine_version"),
                            unless_empty(&D::engine_version))}};
  return t;
}

json to_json(const RunDigest& d) { return document::write(d); }

RunDigest digest_from_json(const json& j) { return document::read<RunDigest>(j); }

}  // namespace wetgran::analysis
