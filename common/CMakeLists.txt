# Small helpers shared by the engine, wgsim and the daemon, with no I/O: the identity hash, the CPU clock, text
# made printable for error messages, the "did you mean" of unknown names.
add_library(wetgran_support STATIC src/support/fnv1a.cpp src/support/cpu_clock.cpp src/support/printable_text.cpp
            src/support/edit_distance.cpp)
target_include_directories(wetgran_support PUBLIC include)
target_link_libraries(wetgran_support PRIVATE wetgran_warnings)

# Writing files atomically (wgsim's results and progress, the daemon's job and port files).
add_library(wetgran_files STATIC src/support/atomic_file.cpp)
target_include_directories(wetgran_files PUBLIC include)
target_link_libraries(wetgran_files PRIVATE wetgran_warnings)

# gzip compression of stored results (wgsim's worker writes them, the daemon keeps and serves them).
add_library(wetgran_gzip STATIC src/support/gzip.cpp)
target_include_directories(wetgran_gzip PUBLIC include)
target_link_libraries(wetgran_gzip PRIVATE ZLIB::ZLIB wetgran_warnings)

# The engine and the shared types (run spec, parameter tables, results): a library with no I/O.
file(GLOB WETGRAN_ENGINE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/engine/*.cpp)
file(GLOB WETGRAN_PARAMETER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/parameters/*.cpp)
add_library(wetgran_engine STATIC src/run/run_spec.cpp src/run/run_limits.cpp src/run/run_cost.cpp src/run/run_result.cpp
            ${WETGRAN_PARAMETER_SOURCES} ${WETGRAN_ENGINE_SOURCES})
target_include_directories(wetgran_engine PUBLIC include PRIVATE src)
target_link_libraries(wetgran_engine PUBLIC wetgran_support nlohmann_json::nlohmann_json Threads::Threads
                      PRIVATE ZLIB::ZLIB wetgran_warnings)
# The pair loop's vector kernels (engine/pair_kernel.h) are compiled for their instruction sets and run only
# where the CPU has them; the rest of the binary stays baseline x86-64. No fused multiply-add in the pair loop,
# nor in the loops compiled for several instruction sets (engine/target_clones.h: Gear5, the stripe sums, the cosine
# field, the list's displacement check, the wrap's test), so that every variant gives the same bits.
set_source_files_properties(src/engine/pair_forces.cpp src/engine/gear5.cpp src/engine/stripe_profile.cpp
                            src/engine/cosine_field.cpp src/engine/neighbor_list.cpp src/engine/dynamics.cpp
                            PROPERTIES COMPILE_OPTIONS "-ffp-contract=off")
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  set_source_files_properties(src/engine/pair_kernel_avx2.cpp PROPERTIES COMPILE_OPTIONS
                              "-mavx2;-mpopcnt;-ffp-contract=off")
  set_source_files_properties(src/engine/pair_kernel_avx512.cpp PROPERTIES COMPILE_OPTIONS
                              "-mavx512f;-mavx512dq;-mavx512bw;-mavx512vl;-mpopcnt;-ffp-contract=off")
endif()
# The engine's sources are compiled one by one in a unity build too (-DCMAKE_UNITY_BUILD=ON, scripts/build.sh):
# the step's code is then the code the benchmarks measured (docs/engine.md, Speed).
set_source_files_properties(${WETGRAN_ENGINE_SOURCES} PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)

# The analysis layer (fits, filter, theory), on result JSON.
file(GLOB WETGRAN_ANALYSIS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/analysis/*.cpp)
add_library(wetgran_analysis STATIC ${WETGRAN_ANALYSIS_SOURCES} src/support/document.cpp)
target_include_directories(wetgran_analysis PUBLIC include PRIVATE src)
target_link_libraries(wetgran_analysis PUBLIC wetgran_engine nlohmann_json::nlohmann_json Eigen3::Eigen
                      PRIVATE Boost::headers wetgran_warnings)

# The stored form of a result (wetgran/run/stored_result.h): made by wgsim's worker, read by the daemon.
add_library(wetgran_stored_result STATIC src/run/stored_result.cpp)
target_include_directories(wetgran_stored_result PUBLIC include)
target_link_libraries(wetgran_stored_result PUBLIC wetgran_analysis wetgran_gzip wetgran_files
                      PRIVATE wetgran_warnings)

# Human-readable output shared by wgsim and wgclient: number formats, plain-text tables, the fit report
# (printed from the analysis layer's types).
file(GLOB WETGRAN_REPORT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/report/*.cpp)
add_library(wetgran_report STATIC ${WETGRAN_REPORT_SOURCES})
target_include_directories(wetgran_report PUBLIC include)
target_link_libraries(wetgran_report PUBLIC wetgran_analysis nlohmann_json::nlohmann_json PRIVATE wetgran_provenance
                      wetgran_warnings)

# Command-line pieces shared by wgsim and wgclient: unknown options and commands with the nearest name.
file(GLOB WETGRAN_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/cli/*.cpp)
add_library(wetgran_cli STATIC ${WETGRAN_CLI_SOURCES})
target_include_directories(wetgran_cli PUBLIC include)
target_link_libraries(wetgran_cli PUBLIC CLI11::CLI11 wetgran_engine PRIVATE wetgran_warnings)

# Provenance of results and fits (wetgran/support/provenance.h): the build facts, with the commit at
# configure time.
find_package(Git QUIET)
set(WG_BUILD_COMMIT "unknown")
if(GIT_FOUND)
  execute_process(COMMAND ${GIT_EXECUTABLE} rev-parse --short=12 HEAD WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                  OUTPUT_VARIABLE WG_GIT_HEAD OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE WG_GIT_RC)
  if(WG_GIT_RC EQUAL 0 AND WG_GIT_HEAD)
    set(WG_BUILD_COMMIT ${WG_GIT_HEAD})
  endif()
endif()
# The software citation (wgclient cite): the programs' version and the year of the commit built (the
# configure date's year outside a git checkout).
string(TIMESTAMP WG_RELEASE_YEAR "%Y" UTC)
if(GIT_FOUND)
  execute_process(COMMAND ${GIT_EXECUTABLE} log -1 --format=%cd --date=format:%Y WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                  OUTPUT_VARIABLE WG_GIT_YEAR OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE WG_GIT_RC)
  if(WG_GIT_RC EQUAL 0 AND WG_GIT_YEAR MATCHES "^[0-9][0-9][0-9][0-9]$")
    set(WG_RELEASE_YEAR ${WG_GIT_YEAR})
  endif()
endif()
set_source_files_properties(src/report/citation.cpp PROPERTIES COMPILE_DEFINITIONS
                            "WG_PROGRAM_VERSION=\"${PROJECT_VERSION}\";WG_RELEASE_YEAR=\"${WG_RELEASE_YEAR}\"")
add_library(wetgran_provenance STATIC src/support/provenance.cpp)
target_include_directories(wetgran_provenance PUBLIC include)
target_link_libraries(wetgran_provenance PUBLIC nlohmann_json::nlohmann_json PRIVATE wetgran_engine wetgran_warnings)
target_compile_definitions(wetgran_provenance PRIVATE WG_BUILD_COMMIT="${WG_BUILD_COMMIT}"
                           WG_BUILD_COMPILER="${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}"
                           WG_BUILD_TYPE="${CMAKE_BUILD_TYPE}")

file(GLOB WGSIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/wgsim/*.cpp)
add_executable(wgsim ${WGSIM_SOURCES})
target_link_libraries(wgsim PRIVATE wetgran_engine wetgran_analysis wetgran_report wetgran_cli wetgran_files
                      wetgran_provenance wetgran_stored_result
                      CLI11::CLI11 wetgran_warnings)

