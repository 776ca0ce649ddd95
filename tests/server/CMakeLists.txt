# Server tests: a real wgserverd process on a temp SQLite file, spoken to over loopback HTTP, plus
# in-process tests of the store and of the socket-free request handler.
file(GLOB WG_SERVER_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(test_server ${WG_SERVER_TEST_SOURCES})
target_link_libraries(test_server PRIVATE wetgran_server GTest::gtest GTest::gtest_main wetgran_warnings)
target_compile_definitions(test_server PRIVATE WGSERVERD_PATH="$<TARGET_FILE:wgserverd>"
                           WG_SERVER_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
                           WG_FUZZ_REGRESSIONS="${PROJECT_SOURCE_DIR}/fuzz/regressions")
add_dependencies(test_server wgserverd wgsim)
include(GoogleTest)
gtest_discover_tests(test_server TEST_PREFIX "server." DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)

# The answers of the analysis routes (critical forces, stress flow, fits, shear bands), GET /v1/health, the
# export's dictionaries, the studies and the acceptance verdicts recorded from these tests
# (WETGRAN_RECORD_RESPONSES) and validated against the OpenAPI document with Debian's python3-jsonschema.
add_test(NAME server.responses_match_the_openapi_document
         COMMAND ${WG_DEBIAN_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/response_schemas.py $<TARGET_FILE:test_server>
                 ${PROJECT_SOURCE_DIR}/server/openapi/openapi.json "CriticalForces.*:StressFlow.*:RunSelection.*:Sweeps.SmallSweepToCompletionAndItsFit:Http.*:Export.TheDataDictionaryIsTheExportsColumnsWithUnits:Studies.LooseTargetIsMetAndSharesRuns:CriticalStudies.ConvergesWithExtendedHoldsCountedOnce:Acceptance.VerdictsAreTheAnalysisLibrarysUnderEveryFilterOption"
                 ${PROJECT_SOURCE_DIR}/tests/analysis/documents)
set_tests_properties(server.responses_match_the_openapi_document PROPERTIES TIMEOUT 600)
