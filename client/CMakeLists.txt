# wgclient: the command-line client of wgserverd (docs/client.md). Everything but main() lives in
# wgclient_core so that the tests can reach the formatting, parsing and HTTP pieces directly.
file(GLOB WGCLIENT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/src/commands/*.cpp)
list(REMOVE_ITEM WGCLIENT_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/src/main.cpp)
add_library(wgclient_core STATIC ${WGCLIENT_SOURCES})
target_include_directories(wgclient_core PUBLIC src)
target_link_libraries(wgclient_core PUBLIC wetgran_report wetgran_cli nlohmann_json::nlohmann_json CLI11::CLI11
                      Boost::headers Threads::Threads PRIVATE wetgran_warnings)
target_compile_definitions(wgclient_core PUBLIC BOOST_ASIO_NO_DEPRECATED BOOST_BEAST_USE_STD_STRING_VIEW
                           PRIVATE WETGRAN_VERSION="${PROJECT_VERSION}")

add_executable(wgclient src/main.cpp)
target_link_libraries(wgclient PRIVATE wgclient_core wetgran_warnings)
target_compile_definitions(wgclient PRIVATE WETGRAN_VERSION="${PROJECT_VERSION}")

include(GNUInstallDirs)
install(TARGETS wgclient RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
