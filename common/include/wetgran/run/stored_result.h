// The stored form of a run result: what the daemon's store keeps for a done run, made by the worker that ran it.
// `wgsim --job ... --out DIR/result.json --ingest-files` writes these files into DIR before result.json:
//   result.summary.json  {"result_json_bytes": the size of result.json, "fields": the result's status, error,
//                         cpu_seconds, wall_seconds and checkpoint_note (those it has), and for an ok result
//                         "result_gzip_bytes", "frame_gzip_bytes" (null: no frame), "digests" (kDigestVariants
//                         digest JSON texts or null), "digest_errors", "cosine_digest", "cosine_digest_error"}
//   result.stored.gz     an ok result without its frame, gzip-compressed (the JSON text as result.json has it)
//   frame.stored.gz      an ok result's frame, gzip-compressed; absent when the result has none
// The daemon reads these as bytes and never parses result.json. The digests are of the result as its text reads
// (a shear run: the four filter variants; a cosine run: the cosine digest), with an empty "id" that the daemon
// fills in (with_run_id). A summary whose result_json_bytes is not result.json's size belongs to another
// attempt's result: it, and any piece whose size is not the one it names, is refused.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "wetgran/analysis/filter.h"

namespace wetgran {

inline constexpr const char* kResultFile = "result.json";
inline constexpr const char* kResultSummaryFile = "result.summary.json";
inline constexpr const char* kStoredResultFile = "result.stored.gz";
inline constexpr const char* kStoredFrameFile = "frame.stored.gz";
// Every file of a worker's result, result.json last.
inline constexpr const char* kResultFiles[] = {kResultSummaryFile, kStoredResultFile, kStoredFrameFile, kResultFile};

// Digest variants stored per done shear run: filter mode (local, amplitude) x instantaneous/window at the
// default threshold of the analysis-option table. Variant v: amplitude when bit 1 is set, window when bit 0 is.
inline constexpr int kDigestVariants = 4;
analysis::FilterOptions digest_variant_filter(int variant);
// The variant of a filter mode and profile choice: the inverse of digest_variant_filter.
inline constexpr int digest_variant(bool amplitude, bool window) { return (amplitude ? 2 : 0) + (window ? 1 : 0); }

// What the store keeps of an ok result besides its fields.
struct StoredBodies {
  std::string result_gzip;                 // the result without its frame
  std::optional<std::string> frame_gzip;   // its frame, if it has one
  std::array<std::optional<std::string>, kDigestVariants> digests;  // shear runs; null: the filter cannot read it
  std::array<std::optional<std::string>, kDigestVariants> digest_errors;  // why a variant has no digest
  std::optional<std::string> cosine_digest;        // cosine runs
  std::optional<std::string> cosine_digest_error;  // why a cosine run has none
};

struct StoredResult {
  nlohmann::json fields;                // status, error, cpu_seconds, wall_seconds, checkpoint_note (those it has)
  std::optional<StoredBodies> bodies;   // ok results only
};

// The stored form of a result (consumed: its frame is moved out). Its text is compressed while it is serialised.
StoredResult make_stored_result(nlohmann::json result);

// Writes the summary and an ok result's pieces into `dir` (each atomically), for a result.json of
// `result_json_bytes` bytes written after them. Throws as support::write_atomically does.
void write_stored_result(const std::filesystem::path& dir, const StoredResult& stored, std::uint64_t result_json_bytes);

// A worker's result files that cannot be used: what() names the file and what is wrong with it.
class StoredResultError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The stored result in `dir`: nullopt when there is no result.json. With `bodies`, an ok result's pieces are
// read too. Throws StoredResultError when the summary is missing, damaged or of another result.json, or an ok
// result's pieces are.
std::optional<StoredResult> read_stored_result(const std::filesystem::path& dir, bool bodies);

// A digest text with an empty "id" (as the worker writes it) with `run_id` instead.
std::string with_run_id(const std::string& digest, const std::string& run_id);

}  // namespace wetgran
