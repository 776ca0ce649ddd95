# Analysis tests: synthetic result JSON built in the tests, the fits against known flow curves, the
# `wgsim fit` command (its source is compiled in), and one end-to-end test on short real engine runs.
file(GLOB ANALYSIS_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
add_executable(test_analysis ${ANALYSIS_TEST_SOURCES} ${PROJECT_SOURCE_DIR}/common/wgsim/fit_command.cpp)
target_include_directories(test_analysis PRIVATE ${PROJECT_SOURCE_DIR}/common/wgsim ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(test_analysis PRIVATE wetgran_analysis wetgran_report wetgran_cli CLI11::CLI11 GTest::gtest_main wetgran_warnings)
gtest_discover_tests(test_analysis TEST_PREFIX "analysis." DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
# The fixed documents and reports of test_documents.cpp.
target_compile_definitions(test_analysis PRIVATE WETGRAN_ANALYSIS_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
