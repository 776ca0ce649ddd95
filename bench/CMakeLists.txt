# Benchmarks are commands, not tests: `build/bench/bench_engine` prints ns per particle-step.
add_executable(bench_engine bench_engine.cpp)
target_include_directories(bench_engine PRIVATE ${PROJECT_SOURCE_DIR}/common/src)
target_link_libraries(bench_engine PRIVATE wetgran_engine wetgran_files benchmark::benchmark wetgran_warnings)

# `build/bench/bench_kernels`: the pair loop and Gear5 per disk against system size.
add_executable(bench_kernels bench_kernels.cpp)
target_include_directories(bench_kernels PRIVATE ${PROJECT_SOURCE_DIR}/common/src)
target_link_libraries(bench_kernels PRIVATE wetgran_engine benchmark::benchmark wetgran_warnings)
