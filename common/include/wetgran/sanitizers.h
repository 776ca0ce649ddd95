// Whether this build runs under AddressSanitizer (the sanitizer tree, docs/testing.md). ASan reserves
// terabytes of shadow address space and inflates resident memory, so address-space limits and memory
// measurements do not apply there.
#pragma once

namespace wetgran {

#if defined(__SANITIZE_ADDRESS__)
inline constexpr bool kAddressSanitizer = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
inline constexpr bool kAddressSanitizer = true;
#else
inline constexpr bool kAddressSanitizer = false;
#endif
#else
inline constexpr bool kAddressSanitizer = false;
#endif

}  // namespace wetgran
