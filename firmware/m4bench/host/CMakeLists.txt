# Host side of the Cortex-M4F bench (scripts/bench-m4): the generator of the
# M4 program's inputs and expected results, built over the repository's own
# core, analysis and C API targets (the whole project as a subdirectory,
# EXCLUDE_FROM_ALL: only what the generator links is built; no tests,
# tools, benchmarks, Python or Simbody).
cmake_minimum_required(VERSION 3.25)
project(swashplate_m4bench_host LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
get_filename_component(SWP_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/../../.. ABSOLUTE)

foreach(opt SWASHPLATE_BUILD_TESTS SWASHPLATE_BUILD_TOOLS SWASHPLATE_BUILD_BENCH SWASHPLATE_PYTHON
            SWASHPLATE_WITH_SIMBODY SWASHPLATE_FUZZ)
  set(${opt} OFF CACHE BOOL "off in the M4 bench's host build" FORCE)
endforeach()
add_subdirectory(${SWP_ROOT} swashplate EXCLUDE_FROM_ALL)

add_executable(m4bench_generate ../generate_data.cpp)
target_include_directories(m4bench_generate PRIVATE ${SWP_ROOT}/bench ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(m4bench_generate PRIVATE swashplate_core swashplate_analysis swashplate_io swashplate_c)
target_compile_options(m4bench_generate PRIVATE -Wall -Wextra)
