// GET /v1/export written as it arrives, byte for byte, to a stream, with its rows counted: the one reader of
// the tidy export for `wgclient export` and `wgclient fetch --format csv`.
#pragma once

#include <ostream>

#include "api.h"

namespace wgclient {

// Writes the export of query `q` to `out`; returns its rows (csv: the lines less the header; jsonl: the lines).
// Throws as Api::get_streamed does.
std::size_t stream_export(const Api& api, const Query& q, bool csv, std::ostream& out);

}  // namespace wgclient
