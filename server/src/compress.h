// gzip (RFC 1952) compression of stored result documents. Stored gzip bodies can be sent as-is to
// clients that accept Content-Encoding: gzip.
#pragma once

#include <string>
#include <string_view>

namespace wetgran::server {

// False when built without zlib: then results are stored uncompressed ("identity").
bool gzip_available();
std::string gzip_compress(std::string_view data, int level = 6);
// Throws std::runtime_error on corrupt input.
std::string gzip_decompress(std::string_view data);

}  // namespace wetgran::server
