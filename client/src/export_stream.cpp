#include "export_stream.h"

#include <algorithm>

namespace wgclient {

std::size_t stream_export(const Api& api, const Query& q, bool csv, std::ostream& out) {
  std::size_t lines = 0;
  api.get_streamed("/v1/export", q, [&](std::string_view piece) {
    out.write(piece.data(), static_cast<std::streamsize>(piece.size()));
    lines += static_cast<std::size_t>(std::count(piece.begin(), piece.end(), '\n'));
  });
  return csv && lines > 0 ? lines - 1 : lines;
}

}  // namespace wgclient
