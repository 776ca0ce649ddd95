// wg_openapi_documents [--check] FILE: writes the analysis documents' components, generated from their field
// tables, into the OpenAPI file FILE (server/openapi/openapi.json); with --check, writes nothing and exits 1
// when FILE differs from what the tables give.
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

#include "api/openapi_documents.h"

int main(int argc, char** argv) {
  const bool check = argc == 3 && std::string(argv[1]) == "--check";
  if (argc != 2 && !check) {
    std::cerr << "usage: wg_openapi_documents [--check] openapi.json\n";
    return 2;
  }
  const std::string path = argv[argc - 1];
  std::ifstream in(path);
  if (!in) {
    std::cerr << "wg_openapi_documents: cannot read " << path << "\n";
    return 2;
  }
  std::stringstream text;
  text << in.rdbuf();
  const std::string generated = wetgran::server::with_document_components(text.str());
  if (check) {
    if (generated == text.str()) return 0;
    std::cerr << path << ": the document components differ from the field tables; run "
              << "`cmake --build build --target update_openapi_documents`\n";
    return 1;
  }
  std::ofstream(path) << generated;
  return 0;
}
