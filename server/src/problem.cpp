#include "problem.h"

namespace wetgran::server {

ApiError::ApiError(int status, std::string slug, std::string detail, std::string field, std::string allowed)
    : std::runtime_error(detail),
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
