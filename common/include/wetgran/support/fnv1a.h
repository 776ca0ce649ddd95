// A stable 64-bit hash of a string, for identities (run ids, sweep request hashes, work-directory names),
// not for security. FNV-1a with the 64-bit prime 1099511628211 and the start value 1469598103934665603:
// that start value is the one every stored run id was made with, so it stays, although it is not FNV's
// published offset basis (14695981039346656037). Written here because the hash must never change with a
// library's version.
#pragma once

#include <cstdint>
#include <string_view>
#include <string>

namespace wetgran::support {

std::uint64_t fnv1a(std::string_view text);
// fnv1a(text) as 16 lower-case hex digits.
std::string fnv1a_hex(std::string_view text);

}  // namespace wetgran::support
