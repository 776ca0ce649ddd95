// RFC 9457 problem details. Domain code throws ApiError (or wetgran::ValidationError); the router turns
// them into an application/problem+json response at the edge: type, title, status, detail, instance,
// plus "field" (the request field at fault, or null) and "allowed" (its allowed values or range, or null).
#pragma once

#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "store/store_error.h"

namespace wetgran::server {

class ApiError : public std::runtime_error {
 public:
  // slug names the problem type: "urn:wetgran:problem:<slug>". what() is the detail made printable
  // (wetgran/support/printable_text.h), for logs; the problem document carries detail() as given.
  ApiError(int status, std::string slug, std::string detail, std::string field = {}, std::string allowed = {});

  int status() const { return status_; }
  const std::string& slug() const { return slug_; }
  const std::string& detail() const { return detail_; }
  const std::string& field() const { return field_; }
  const std::string& allowed() const { return allowed_; }
  // Seconds a client should wait before it retries (a 503): answered as the Retry-After header; 0: none.
  int retry_after() const { return retry_after_; }
  ApiError& with_retry_after(int seconds) {
    retry_after_ = seconds;
    return *this;
  }

 private:
  int status_;
  std::string slug_, detail_, field_, allowed_;
  int retry_after_ = 0;
};

// Convenience constructors for the statuses the API uses.
ApiError bad_request(std::string detail, std::string field = {}, std::string allowed = {});        // 400
ApiError unprocessable(std::string detail, std::string field = {}, std::string allowed = {});      // 422
ApiError not_found(std::string detail, std::string field = {}, std::string allowed = {});          // 404
ApiError conflict(std::string detail, std::string field = {}, std::string allowed = {});           // 409

// A request the store could not carry out (nothing was stored): 507 "insufficient-storage" when its disk
// is full; 503 "store-unavailable" for an I/O error, a read-only store or a lock held by another process
// (answered with Retry-After: kStoreRetryAfterSeconds); 500 "store-damaged" for a damaged file and 500
// "internal-error" otherwise. The detail gives a short reason, never SQLite's text (that goes to the log).
ApiError store_problem(const StoreError& e);
inline constexpr int kStoreRetryAfterSeconds = 5;

// The standard reason phrase of an HTTP status ("Not Found").
const char* status_title(int status);

// {type, title, status, detail, instance, field, allowed}
nlohmann::json problem_json(const ApiError& e, const std::string& instance);

inline constexpr const char* kProblemContentType = "application/problem+json";

}  // namespace wetgran::server
