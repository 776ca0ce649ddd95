file(GLOB ENGINE_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
list(FILTER ENGINE_TEST_SOURCES EXCLUDE REGEX "test_wgsim_cli\\.cpp$")
add_executable(test_engine ${ENGINE_TEST_SOURCES})
# Tests reach the engine's internals (force laws, box, integrators) to build hand-made configurations.
target_include_directories(test_engine PRIVATE ${PROJECT_SOURCE_DIR}/common/src ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(test_engine PRIVATE wetgran_engine wetgran_files ZLIB::ZLIB GTest::gtest_main wetgran_warnings)
gtest_discover_tests(test_engine TEST_PREFIX "engine." DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
# The force, ledger and determinism tests and the step on threads again on each pair kernel (engine/pair_kernel.h;
# the run above uses the best kernel the CPU runs), chosen by WETGRAN_PAIR_KERNEL (test_pair_kernels.cpp); a kernel
# the CPU lacks skips them.
foreach(kernel scalar avx2 avx512)
  add_test(NAME engine.on_kernel.${kernel} COMMAND test_engine
           "--gtest_filter=TwoDisks.*:LeesEdwards.*:Integrators.*:Protocol.SteadyShear*:Protocol.Unsheared*:Protocol.SameSeed*:Protocol.DryRun*:CosineRun.Ledger*:Threads.Sweep*")
  set_tests_properties(engine.on_kernel.${kernel} PROPERTIES ENVIRONMENT WETGRAN_PAIR_KERNEL=${kernel} TIMEOUT 600)
endforeach()

# wgsim as a user runs it: exit codes, messages, files; the cost model against its real memory use.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/test_wgsim_cli.cpp)
  add_executable(test_wgsim_cli test_wgsim_cli.cpp)
  target_link_libraries(test_wgsim_cli PRIVATE wetgran_engine nlohmann_json::nlohmann_json GTest::gtest_main wetgran_warnings)
  target_compile_definitions(test_wgsim_cli PRIVATE WGSIM_PATH="$<TARGET_FILE:wgsim>"
                             WETGRAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(test_wgsim_cli wgsim)
  gtest_discover_tests(test_wgsim_cli TEST_PREFIX "wgsim." DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endif()

# The validation studies in their smoke form (docs/validation.md): the same scripts, tiny grids.
foreach(study flow-curves collapse work-precision extremes hardness strain universality size flow-shape)
  add_test(NAME studies.smoke.${study}
           COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/study-${study}.sh --smoke)
  set_tests_properties(studies.smoke.${study} PROPERTIES TIMEOUT 600
    ENVIRONMENT "WGSIM=$<TARGET_FILE:wgsim>;OUT=${CMAKE_BINARY_DIR}/studies-smoke/${study};JOBS=1")
endforeach()
# The planner's benchmark runs studies on a daemon: its smoke form where the daemon is built.
if(TARGET wgserverd)
  add_test(NAME studies.smoke.planner COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/study-planner.sh --smoke)
  set_tests_properties(studies.smoke.planner PROPERTIES TIMEOUT 600
    ENVIRONMENT
    "WGSIM=$<TARGET_FILE:wgsim>;WGSERVERD=$<TARGET_FILE:wgserverd>;OUT=${CMAKE_BINARY_DIR}/studies-smoke/planner")
  # Fig. 2 through critical-force studies on a daemon (its binaries: the build's server/, client/, common/).
  add_test(NAME studies.smoke.fig2 COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/study-fig2.sh --smoke)
  set_tests_properties(studies.smoke.fig2 PROPERTIES TIMEOUT 600
    ENVIRONMENT "BUILD=${CMAKE_BINARY_DIR};OUT=${CMAKE_BINARY_DIR}/studies-smoke/fig2")
  # The stress protocol's thresholds and flow curve on a daemon, likewise.
  add_test(NAME studies.smoke.stress COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/study-stress.sh --smoke)
  set_tests_properties(studies.smoke.stress PROPERTIES TIMEOUT 600
    ENVIRONMENT "BUILD=${CMAKE_BINARY_DIR};OUT=${CMAKE_BINARY_DIR}/studies-smoke/stress")
endif()
