# libFuzzer targets (clang, WETGRAN_FUZZ=ON; docs/testing.md). Each target reads its seed corpus from
# fuzz/corpus/<target>/ and its dictionary from fuzz/<target>.dict; scripts/fuzz.sh runs them for a
# while. CTest replays the committed corpus and the regression inputs (fuzz/regressions/<target>/)
# once each, so a fixed finding stays fixed.
add_library(wetgran_fuzz_support STATIC fuzz_daemon.cpp response_check.cpp)
target_include_directories(wetgran_fuzz_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(wetgran_fuzz_support PUBLIC wetgran_server PRIVATE wetgran_warnings)
target_compile_definitions(wetgran_fuzz_support PRIVATE WETGRAN_FUZZ_WEB_ROOT="${PROJECT_SOURCE_DIR}/web")

foreach(target fuzz_http_api fuzz_json_readers)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE wetgran_fuzz_support wetgran_warnings)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  set(inputs ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${target})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${target})
    list(APPEND inputs ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${target})
  endif()
  # -runs=0: run every input of the directories once, then stop.
  add_test(NAME fuzz.replay.${target} COMMAND ${target} -runs=0 ${inputs})
  set_tests_properties(fuzz.replay.${target} PROPERTIES TIMEOUT 300 LABELS "fuzz")
endforeach()
