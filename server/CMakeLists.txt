# wgserverd: the daemon (HTTP API, persistent queue in SQLite, executors on the engine).
include(GNUInstallDirs)

# The OpenAPI document is a plain JSON file (server/openapi/openapi.json), embedded into the binary.
set(WG_OPENAPI_JSON ${CMAKE_CURRENT_SOURCE_DIR}/openapi/openapi.json)
set(WG_OPENAPI_CPP ${CMAKE_CURRENT_BINARY_DIR}/openapi_document.cpp)
add_custom_command(
  OUTPUT ${WG_OPENAPI_CPP}
  COMMAND ${CMAKE_COMMAND} -DIN=${WG_OPENAPI_JSON} -DOUT=${WG_OPENAPI_CPP} -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_text.cmake
  DEPENDS ${WG_OPENAPI_JSON} ${CMAKE_CURRENT_SOURCE_DIR}/embed_text.cmake
  COMMENT "Embedding openapi.json")
# Generated, one string: compiled alone in a unity build (-DCMAKE_UNITY_BUILD=ON), it cannot share a chunk's work.
set_source_files_properties(${WG_OPENAPI_CPP} PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)

# Every part of src/ (docs/server.md, Layout) but the daemon's main; one include root, src/, with the part's
# folder in every include ("store/store.h").
file(GLOB_RECURSE WG_SERVER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
list(REMOVE_ITEM WG_SERVER_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/src/daemon/main.cpp)
add_library(wetgran_server STATIC ${WG_SERVER_SOURCES} ${WG_OPENAPI_CPP})
target_include_directories(wetgran_server PUBLIC src)
target_link_libraries(wetgran_server
  PUBLIC wetgran_engine wetgran_analysis wetgran_stored_result wetgran_gzip wetgran_files wetgran_provenance nlohmann_json::nlohmann_json SQLite::SQLite3
         Boost::headers
         Threads::Threads
  PRIVATE wetgran_warnings)
target_compile_definitions(wetgran_server PUBLIC BOOST_ASIO_NO_DEPRECATED
  PRIVATE WETGRAN_SOURCE_WEB_DIR="${PROJECT_SOURCE_DIR}/web"
          WETGRAN_INSTALL_WEB_DIR="${CMAKE_INSTALL_FULL_DATADIR}/wetgran/web"
          WETGRAN_VERSION="${PROJECT_VERSION}")

add_executable(wgserverd src/daemon/main.cpp)
target_link_libraries(wgserverd PRIVATE wetgran_server CLI11::CLI11 wetgran_warnings)

add_executable(wgbench_api bench/bench_api.cpp)
target_link_libraries(wgbench_api PRIVATE wetgran_server CLI11::CLI11 wetgran_warnings)
target_compile_definitions(wgbench_api PRIVATE WGSERVERD_PATH="$<TARGET_FILE:wgserverd>")
add_dependencies(wgbench_api wgserverd)

install(TARGETS wgserverd RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# The OpenAPI components of the analysis documents from their field tables (server/src/api/openapi_documents.h):
# `--target update_openapi_documents` rewrites them in openapi.json; the test fails while they differ.
add_executable(wg_openapi_documents tools/openapi_documents_main.cpp)
target_link_libraries(wg_openapi_documents PRIVATE wetgran_server wetgran_warnings)
add_custom_target(update_openapi_documents COMMAND wg_openapi_documents ${WG_OPENAPI_JSON}
                  COMMENT "Writing the document components of openapi.json from the field tables")
add_test(NAME server.openapi_documents_are_the_tables COMMAND wg_openapi_documents --check ${WG_OPENAPI_JSON})
