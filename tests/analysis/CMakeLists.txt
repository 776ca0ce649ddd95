# Analysis tests: synthetic result JSON built in the tests, the fits against known flow curves, the
# `wgsim fit` command (its sources but main.cpp are compiled in), and one end-to-end test on short real
# engine runs.
file(GLOB ANALYSIS_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
list(FILTER ANALYSIS_TEST_SOURCES EXCLUDE REGEX "test_wgsim_critical\\.cpp$")
file(GLOB WGSIM_FIT_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/common/wgsim/*.cpp)
list(FILTER WGSIM_FIT_SOURCES EXCLUDE REGEX "/main\\.cpp$")
add_executable(test_analysis ${ANALYSIS_TEST_SOURCES} ${WGSIM_FIT_SOURCES})
target_include_directories(test_analysis PRIVATE ${PROJECT_SOURCE_DIR}/common/wgsim ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(test_analysis PRIVATE wetgran_analysis wetgran_report wetgran_cli wetgran_files CLI11::CLI11 GTest::gtest_main
                      wetgran_warnings)
gtest_discover_tests(test_analysis TEST_PREFIX "analysis." DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
# The fixed documents and reports of test_documents.cpp.
target_compile_definitions(test_analysis PRIVATE WETGRAN_ANALYSIS_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
# The stored example documents of test_document_tables.cpp, with the inputs they were computed from (the
# digests: results of the regression references).
target_compile_definitions(test_analysis PRIVATE WETGRAN_ANALYSIS_DOCUMENTS="${CMAKE_CURRENT_SOURCE_DIR}/documents"
                           WETGRAN_DOCS_DIR="${PROJECT_SOURCE_DIR}/docs"
                           WETGRAN_RESULTS_DIR="${PROJECT_SOURCE_DIR}/tests/regression/reference")

# `wgsim fit --critical / --universality` as a user runs it: the real wgsim binary as a child process.
add_executable(test_wgsim_critical test_wgsim_critical.cpp)
target_include_directories(test_wgsim_critical PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(test_wgsim_critical PRIVATE wetgran_analysis GTest::gtest_main wetgran_warnings)
target_compile_definitions(test_wgsim_critical PRIVATE WGSIM_PATH="$<TARGET_FILE:wgsim>")
add_dependencies(test_wgsim_critical wgsim)
gtest_discover_tests(test_wgsim_critical TEST_PREFIX "analysis.wgsim." DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
