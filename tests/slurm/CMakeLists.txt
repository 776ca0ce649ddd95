# Slurm executor tests. test_slurm_unit: the executor's pure helpers (cost model, time limit, parsing of
# squeue/scontrol/sacct, failure reasons), no Slurm needed. test_slurm: one shared body of daemon
# integration tests (sweep, cancel, failing run, restart mid-sweep) run against the local executor and
# against a real single-node Slurm on loopback, started by scripts/slurm-up.sh (fixture "slurm").
add_executable(test_slurm_unit test_slurm_unit.cpp)
target_link_libraries(test_slurm_unit PRIVATE wetgran_server GTest::gtest GTest::gtest_main wetgran_warnings)
gtest_discover_tests(test_slurm_unit TEST_PREFIX "slurm.unit." DISCOVERY_TIMEOUT 60)

find_program(WG_SBATCH sbatch)
find_program(WG_SLURMCTLD slurmctld PATHS /usr/sbin)
if(NOT WG_SBATCH OR NOT WG_SLURMCTLD)
  message(STATUS "Slurm not installed: the Slurm integration tests are not built (scripts/install-deps.sh)")
  return()
endif()

add_executable(test_slurm test_executors.cpp ${PROJECT_SOURCE_DIR}/tests/server/test_support.cpp)
target_include_directories(test_slurm PRIVATE ${PROJECT_SOURCE_DIR}/tests/server)
target_link_libraries(test_slurm PRIVATE wetgran_server GTest::gtest GTest::gtest_main wetgran_warnings)
target_compile_definitions(test_slurm PRIVATE
  WGSERVERD_PATH="$<TARGET_FILE:wgserverd>"
  WGSIM_PATH="$<TARGET_FILE:wgsim>"
  WG_SLURM_FIXTURE="${CMAKE_CURRENT_SOURCE_DIR}/slurm-fixture.sh")
add_dependencies(test_slurm wgserverd wgsim)

add_test(NAME slurm.cluster.up COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/slurm-fixture.sh up)
add_test(NAME slurm.cluster.down COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/slurm-fixture.sh down)
set_tests_properties(slurm.cluster.up PROPERTIES FIXTURES_SETUP slurm TIMEOUT 90)
# Up to 20 s for the jobs and 20 s for the daemons to take SIGTERM (then SIGKILL); slower in a container.
set_tests_properties(slurm.cluster.down PROPERTIES FIXTURES_CLEANUP slurm TIMEOUT 120)
# 300 s: the time-limit test waits up to 30 s for Slurm's limit check and computes its run twice.
gtest_discover_tests(test_slurm TEST_PREFIX "slurm." DISCOVERY_TIMEOUT 60
  PROPERTIES TIMEOUT 300 FIXTURES_REQUIRED slurm RESOURCE_LOCK slurm_cluster)
