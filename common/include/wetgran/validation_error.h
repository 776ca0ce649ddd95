// The error of a value that is missing, malformed or out of range, for every reader of parameters.
#pragma once

#include <stdexcept>
#include <string>

namespace wetgran {

// `field` is the JSON name; `allowed` names the range. what() reads "field: message (allowed: ...)", made
// printable (wetgran/support/printable_text.h): a field name with a NUL or bytes that are not UTF-8 still
// gives the whole message. field(), detail() and allowed() are as given.
class ValidationError : public std::runtime_error {
 public:
  ValidationError(std::string field, std::string message, std::string allowed);
  const std::string& field() const { return field_; }
  const std::string& allowed() const { return allowed_; }
  const std::string& detail() const { return detail_; }

 private:
  std::string field_, allowed_, detail_;
};

}  // namespace wetgran
