#include "wetgran/run/stored_result.h"

#include <fstream>
#include <ostream>
#include <sstream>

#include "wetgran/analysis.h"
#include "wetgran/parameters/run_parameters.h"
#include "wetgran/run/run_result.h"
#include "wetgran/run/run_spec.h"
#include "wetgran/support/atomic_file.h"
#include "wetgran/support/gzip.h"

namespace wetgran {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// The fields of a result the daemon reads (run_outcome.cpp, the executors).
constexpr const char* kFields[] = {"status", "error", "cpu_seconds", "wall_seconds", "checkpoint_note"};

// The protocol a result was run with: its params' protocol, the table's default (shear) in results of
// engines before protocols existed.
Protocol result_protocol(const json& result) {
  const auto params = result.find("params");
  if (params == result.end() || !params->is_object()) return Protocol::Shear;
  return protocol_from_string(run_parameter("protocol").take(*params).get<std::string>());
}

// Serialised straight into the compressor: the text (as dump() writes it) is never whole in memory.
std::string gzip_json(const json& j) {
  std::string out;
  GzipWriter gz(out);
  std::ostream os(&gz);
  os << j;
  if (!os) throw std::runtime_error("the result could not be compressed");
  gz.finish();
  return out;
}

json optional_text(const std::optional<std::string>& s) { return s ? json(*s) : json(nullptr); }

std::optional<std::string> text_or_null(const json& summary, const char* key, std::size_t index = SIZE_MAX) {
  auto it = summary.find(key);
  if (it == summary.end()) throw StoredResultError(std::string(kResultSummaryFile) + ": no " + key);
  const json& v = index == SIZE_MAX ? *it : it->at(index);
  if (v.is_null()) return std::nullopt;
  return v.get<std::string>();
}

// A piece of `expected` bytes (null: it must be absent).
std::optional<std::string> read_piece(const fs::path& path, const json& expected) {
  const std::string name = path.filename().string();
  std::ifstream in(path, std::ios::binary);
  if (expected.is_null()) {
    if (in) throw StoredResultError(name + ": present, but " + kResultSummaryFile + " names none");
    return std::nullopt;
  }
  if (!in) throw StoredResultError(name + ": missing");
  std::ostringstream ss;
  ss << in.rdbuf();
  std::string bytes = std::move(ss).str();
  if (bytes.size() != expected.get<std::uint64_t>())
    throw StoredResultError(name + ": " + std::to_string(bytes.size()) + " bytes, " + kResultSummaryFile +
                            " says " + std::to_string(expected.get<std::uint64_t>()));
  return bytes;
}

}  // namespace

analysis::FilterOptions digest_variant_filter(int variant) {
  analysis::FilterOptions f;
  f.mode = (variant & 2) ? analysis::FilterMode::Amplitude : analysis::FilterMode::Local;
  f.use_window = (variant & 1) != 0;
  return f;
}

StoredResult make_stored_result(json result) {
  StoredResult s;
  s.fields = json::object();
  for (const char* f : kFields)
    if (auto it = result.find(f); it != result.end()) s.fields[f] = *it;
  if (result.value("status", std::string()) != to_string(RunStatus::Ok)) return s;
  StoredBodies& b = s.bodies.emplace();
  // The shear digests feed the flow-curve fits and shear bands, which are of shear runs only; the cosine digest
  // feeds the critical-force analysis. A result a digest cannot read is stored without it.
  if (result_protocol(result) == Protocol::Shear) {
    for (int v = 0; v < kDigestVariants; ++v) {
      const auto k = static_cast<std::size_t>(v);
      try {
        b.digests[k] = analysis::to_json(analysis::digest_run(result, digest_variant_filter(v), "")).dump();
      } catch (const std::exception& e) {
        b.digest_errors[k] = e.what();
      }
    }
  } else {
    try {
      b.cosine_digest = analysis::to_json(analysis::cosine_digest_from_result(result, "")).dump();
    } catch (const std::exception& e) {
      b.cosine_digest_error = e.what();
    }
  }
  if (auto it = result.find("frame"); it != result.end()) {
    b.frame_gzip = gzip_json(*it);
    result.erase(it);
  }
  b.result_gzip = gzip_json(result);
  return s;
}

void write_stored_result(const fs::path& dir, const StoredResult& s, std::uint64_t result_json_bytes) {
  json summary = {{"result_json_bytes", result_json_bytes}, {"fields", s.fields}};
  if (const auto& b = s.bodies) {
    summary["result_gzip_bytes"] = b->result_gzip.size();
    summary["frame_gzip_bytes"] = b->frame_gzip ? json(b->frame_gzip->size()) : json(nullptr);
    json digests = json::array(), errors = json::array();
    for (int v = 0; v < kDigestVariants; ++v) {
      digests.push_back(optional_text(b->digests[static_cast<std::size_t>(v)]));
      errors.push_back(optional_text(b->digest_errors[static_cast<std::size_t>(v)]));
    }
    summary["digests"] = std::move(digests);
    summary["digest_errors"] = std::move(errors);
    summary["cosine_digest"] = optional_text(b->cosine_digest);
    summary["cosine_digest_error"] = optional_text(b->cosine_digest_error);
    support::write_atomically(dir / kStoredResultFile, b->result_gzip);
    if (b->frame_gzip) support::write_atomically(dir / kStoredFrameFile, *b->frame_gzip);
  }
  support::write_atomically(dir / kResultSummaryFile, summary.dump());
}

std::optional<StoredResult> read_stored_result(const fs::path& dir, bool bodies) {
  std::error_code ec;
  const auto result_bytes = fs::file_size(dir / kResultFile, ec);
  if (ec) return std::nullopt;
  std::ifstream in(dir / kResultSummaryFile, std::ios::binary);
  if (!in) throw StoredResultError(std::string(kResultSummaryFile) + ": missing");
  try {
    const json summary = json::parse(in);
    if (summary.at("result_json_bytes").get<std::uint64_t>() != result_bytes)
      throw StoredResultError(std::string(kResultSummaryFile) + ": of another " + kResultFile + " (" +
                              std::to_string(summary.at("result_json_bytes").get<std::uint64_t>()) +
                              " bytes, not " + std::to_string(result_bytes) + ")");
    StoredResult s;
    s.fields = summary.at("fields");
    if (!s.fields.is_object() || !s.fields.contains("status"))
      throw StoredResultError(std::string(kResultSummaryFile) + ": no status");
    if (!bodies || s.fields.value("status", std::string()) != to_string(RunStatus::Ok)) return s;
    StoredBodies& b = s.bodies.emplace();
    b.result_gzip = *read_piece(dir / kStoredResultFile, summary.at("result_gzip_bytes"));
    b.frame_gzip = read_piece(dir / kStoredFrameFile, summary.at("frame_gzip_bytes"));
    for (std::size_t v = 0; v < static_cast<std::size_t>(kDigestVariants); ++v) {
      b.digests[v] = text_or_null(summary, "digests", v);
      b.digest_errors[v] = text_or_null(summary, "digest_errors", v);
    }
    b.cosine_digest = text_or_null(summary, "cosine_digest");
    b.cosine_digest_error = text_or_null(summary, "cosine_digest_error");
    return s;
  } catch (const StoredResultError&) {
    throw;
  } catch (const std::exception& e) {
    throw StoredResultError(std::string(kResultSummaryFile) + ": damaged (" + e.what() + ")");
  }
}

std::string with_run_id(const std::string& digest, const std::string& run_id) {
  json j = json::parse(digest);
  j["id"] = run_id;
  return j.dump();
}

}  // namespace wetgran
