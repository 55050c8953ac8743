# SPDX-License-Identifier: BSD-3-Clause
# Benchmarks, built on request: cmake -DHIFES_BUILD_BENCHMARKS=ON (see tests/bench/run.sh).
find_package(benchmark REQUIRED)
add_executable(hifes_bench_inference bench_inference.cpp)
target_link_libraries(hifes_bench_inference PRIVATE hifes::hifes benchmark::benchmark)
target_include_directories(hifes_bench_inference PRIVATE ${PROJECT_SOURCE_DIR}/tests)
add_executable(hifes_robustness robustness.cpp)
target_link_libraries(hifes_robustness PRIVATE hifes::hifes)
target_include_directories(hifes_robustness PRIVATE ${PROJECT_SOURCE_DIR}/tests)
add_executable(hifes_bench_planner bench_planner.cpp)
target_link_libraries(hifes_bench_planner PRIVATE hifes::hifes benchmark::benchmark)
target_include_directories(hifes_bench_planner PRIVATE ${PROJECT_SOURCE_DIR}/tests)
