# Benchmarks: built by default, not run by the tests (scripts/bench runs them).
find_package(benchmark REQUIRED)

add_executable(swashplate_bench bench_core.cpp)
target_link_libraries(swashplate_bench PRIVATE swashplate::swashplate benchmark::benchmark)

# One operation N times, for instruction counts under callgrind (icount.py).
add_executable(swashplate_icount icount.cpp)
target_link_libraries(swashplate_icount PRIVATE swashplate::swashplate)

# Baseline: the Simbody reference on the same states (when it is built).
if(TARGET swashplate_reference)
  target_sources(swashplate_bench PRIVATE bench_reference.cpp)
  target_link_libraries(swashplate_bench PRIVATE swashplate_reference)
endif()
