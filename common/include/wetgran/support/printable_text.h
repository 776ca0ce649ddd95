// Text from a request (a field name, a value) made safe for an error message that passes through a C string
// (std::exception::what(), printf) and for a terminal: a NUL would end the message there, and control
// characters or bytes that are not UTF-8 would garble it.
#pragma once

#include <string>
#include <string_view>

namespace wetgran::support {

// `text` with every control character but newline and tab written as \u00XX (as JSON escapes it) and every
// byte that is not part of a well-formed UTF-8 sequence written as \xNN; other text is kept as it is.
std::string printable_text(std::string_view text);

}  // namespace wetgran::support
