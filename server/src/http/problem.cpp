#include "http/problem.h"

#include "wetgran/support/printable_text.h"

namespace wetgran::server {

ApiError::ApiError(int status, std::string slug, std::string detail, std::string field, std::string allowed)
    : std::runtime_error(support::printable_text(detail)),
      status_(status),
      slug_(std::move(slug)),
      detail_(std::move(detail)),
      field_(std::move(field)),
      allowed_(std::move(allowed)) {}

ApiError bad_request(std::string detail, std::string field, std::string allowed) {
  return ApiError(400, "malformed-request", std::move(detail), std::move(field), std::move(allowed));
}
ApiError unprocessable(std::string detail, std::string field, std::string allowed) {
  return ApiError(422, "out-of-range", std::move(detail), std::move(field), std::move(allowed));
}
ApiError not_found(std::string detail, std::string field, std::string allowed) {
  return ApiError(404, "not-found", std::move(detail), std::move(field), std::move(allowed));
}
ApiError conflict(std::string detail, std::string field, std::string allowed) {
  return ApiError(409, "conflicting-state", std::move(detail), std::move(field), std::move(allowed));
}

ApiError store_problem(const StoreError& e) {
  const std::string reason = store_fault_reason(e.kind());
  switch (e.kind()) {
    case StoreError::Kind::Full:
      return ApiError(507, "insufficient-storage",
                      "the store's disk is full: the request was not carried out and nothing stored has changed; "
                      "try again once space has been freed");
    case StoreError::Kind::IoError:
    case StoreError::Kind::ReadOnly:
    case StoreError::Kind::Busy:
      return ApiError(503, "store-unavailable",
                      "the store cannot be written now (" + reason +
                          "): the request was not carried out and nothing stored has changed; try again in " +
                          std::to_string(kStoreRetryAfterSeconds) + " s");
    case StoreError::Kind::Corrupt:
      return ApiError(500, "store-damaged", "the store file is damaged; the daemon's log says more");
    default:
      return ApiError(500, "internal-error", "internal error in the store; the daemon's log says more");
  }
}

const char* status_title(int status) {
  switch (status) {
    case 200: return "OK";
    case 201: return "Created";
    case 202: return "Accepted";
    case 204: return "No Content";
    case 304: return "Not Modified";
    case 400: return "Bad Request";
    case 401: return "Unauthorized";
    case 403: return "Forbidden";
    case 404: return "Not Found";
    case 405: return "Method Not Allowed";
    case 408: return "Request Timeout";
    case 409: return "Conflict";
    case 411: return "Length Required";
    case 413: return "Content Too Large";
    case 414: return "URI Too Long";
    case 415: return "Unsupported Media Type";
    case 422: return "Unprocessable Content";
    case 431: return "Request Header Fields Too Large";
    case 500: return "Internal Server Error";
    case 501: return "Not Implemented";
    case 503: return "Service Unavailable";
    case 507: return "Insufficient Storage";
    default: return "Error";
  }
}

nlohmann::json problem_json(const ApiError& e, const std::string& instance) {
  nlohmann::json j;
  j["type"] = "urn:wetgran:problem:" + e.slug();
  j["title"] = status_title(e.status());
  j["status"] = e.status();
  j["detail"] = e.detail();
  j["instance"] = instance;
  j["field"] = e.field().empty() ? nlohmann::json(nullptr) : nlohmann::json(e.field());
  j["allowed"] = e.allowed().empty() ? nlohmann::json(nullptr) : nlohmann::json(e.allowed());
  return j;
}

}  // namespace wetgran::server
