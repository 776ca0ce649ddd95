// Decodes a stored result's JSON text with its snapshots handed over a batch at a time, so that the DOM of
// a run's snapshots (several times their text) is never whole in memory: GET /v1/export and
// GET /v1/runs/{id}/acceptance judge and write each batch, then drop it.
#pragma once

#include <cstddef>
#include <functional>
#include <string_view>

#include <nlohmann/json.hpp>

namespace wetgran::server {

inline constexpr std::size_t kSnapshotBatch = 256;  // snapshots decoded, judged and written at a time

// Calls `on_batch(params, snapshots)` with the result's "params" (null when absent) and the next
// `batch_size` elements of its "snapshots" (an array), in order, then returns the rest of the result, its
// "snapshots" an empty array. A result with no snapshots gets one call with an empty array. The snapshots are
// held until "params" has been read (a result writes its keys in order, so "params" comes first).
nlohmann::json decode_in_snapshot_batches(
    std::string_view text, std::size_t batch_size,
    const std::function<void(const nlohmann::json& params, nlohmann::json& snapshots)>& on_batch);

// A result of `params` and `snapshots` alone: what analysis::snapshot_verdicts reads.
nlohmann::json verdict_input(const nlohmann::json& params, nlohmann::json& snapshots);

}  // namespace wetgran::server
