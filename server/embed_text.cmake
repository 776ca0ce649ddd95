# Writes a C++ file defining wetgran::server::openapi_text() from the file IN.
file(READ ${IN} WG_TEXT)
file(WRITE ${OUT} "// Generated from server/openapi/openapi.json; do not edit.\n#include <string_view>\nnamespace wetgran::server {\nstd::string_view openapi_text() {\n  static constexpr std::string_view text = R\"wgopenapi(${WG_TEXT})wgopenapi\";\n  return text;\n}\n}  // namespace wetgran::server\n")
