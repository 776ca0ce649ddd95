# Client tests: unit tests of the formatting, parsing and URL pieces (wgclient_core), and wgclient run
# as a user runs it against a real wgserverd child process (temp --db, free loopback port).
file(GLOB WG_CLIENT_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(test_client ${WG_CLIENT_TEST_SOURCES})
target_link_libraries(test_client PRIVATE wgclient_core GTest::gtest GTest::gtest_main Threads::Threads wetgran_warnings)
target_compile_definitions(test_client PRIVATE WGCLIENT_PATH="$<TARGET_FILE:wgclient>"
                                               WGSERVERD_PATH="$<TARGET_FILE:wgserverd>"
                                               WETGRAN_ANALYSIS_DATA="${PROJECT_SOURCE_DIR}/tests/analysis/data")
add_dependencies(test_client wgclient wgserverd)
include(GoogleTest)
gtest_discover_tests(test_client TEST_PREFIX "client." DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
