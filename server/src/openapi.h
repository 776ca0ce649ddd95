// The OpenAPI 3.1 description of the API, served at /v1/openapi.json. Source: server/openapi/openapi.json,
// embedded at build time (server/embed_text.cmake).
#pragma once

#include <string_view>

namespace wetgran::server {

std::string_view openapi_text();

}  // namespace wetgran::server
