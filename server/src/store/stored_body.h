// A done run's stored result or frame as a streamed HTTP body: read from the store a piece at a time
// (incremental blob I/O) and, for a client that does not accept gzip, decompressed as it is sent. Each
// response holds one piece (kStoredPieceBytes) and the inflater's state, whatever the document's size, and
// nothing between pieces: no read transaction stays open while a slow client takes its time.
#pragma once

#include <cstddef>

#include "http/http_message.h"
#include "store/store.h"

namespace wetgran::server {

inline constexpr std::size_t kStoredPieceBytes = 256 * 1024;  // bytes read from the store, and sent, per piece

// The response to GET of a stored document: 200, application/json, Content-Length (the stored size, or the
// decompressed size the gzip trailer declares), Content-Encoding: gzip when `send_gzip` and it is stored so.
// A piece that cannot be read (the run left "done", the store failed) ends the connection early, so the
// client sees fewer bytes than Content-Length, never a mix of two documents.
HttpResponse stored_body_response(Store& store, const BlobRef& ref, bool send_gzip);

}  // namespace wetgran::server
