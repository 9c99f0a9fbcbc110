# Freestanding Cortex-M4F build of the C API and the float core it needs:
#   scripts/firmware-build   (configures build-arm with toolchain-cortex-m4f.cmake)
# A standalone project: the host project's tests, tools and double-precision
# offline code (params.cpp validate(), dynamics, sizing, ...) are not built.
cmake_minimum_required(VERSION 3.25)
project(swashplate_firmware LANGUAGES C CXX)

# The one optimisation flag set of every firmware target (the library, the
# demonstration ELFs and the bench program), chosen by instructions per call
# and code size together (bench/README.md "Cortex-M4F under QEMU", where the
# candidates are measured). -fno-math-errno always: the core never reads
# errno, so sqrtf is the FPU's vsqrt instead of a call to newlib's errno
# wrapper. CMake's per-build-type flags are emptied: CMAKE_BUILD_TYPE does
# not change the code.
# -DSWP_FW_FLAGS=... replaces them, for measuring other candidates
# (scripts/bench-m4 --flags).
# The choice: -O2 with -O3's inlining limits (GCC 12's values): smaller
# than -O2 and -Os and within 3-5 % of -O3 on every C API entry point.
set(SWP_FW_DEFAULT_FLAGS
    "-O2 -fno-math-errno --param=early-inlining-insns=14 --param=max-inline-insns-single=200 --param=max-inline-insns-auto=30")
set(SWP_FW_FLAGS "" CACHE STRING "Optimisation flags of the firmware build (empty: ${SWP_FW_DEFAULT_FLAGS})")
if(NOT SWP_FW_FLAGS)
  set(SWP_FW_FLAGS "${SWP_FW_DEFAULT_FLAGS}")
endif()
foreach(lang C CXX)
  foreach(config DEBUG RELEASE MINSIZEREL RELWITHDEBINFO)
    set(CMAKE_${lang}_FLAGS_${config} "")
  endforeach()
endforeach()
separate_arguments(SWP_FW_FLAGS_LIST UNIX_COMMAND "${SWP_FW_FLAGS}")
add_compile_options(${SWP_FW_FLAGS_LIST})
add_compile_definitions(NDEBUG)
message(STATUS "swashplate firmware flags: ${SWP_FW_FLAGS}")
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_C_STANDARD 99)

get_filename_component(SWP_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/.. ABSOLUTE)

# Eigen is header-only: take the host's headers (and only them, never /usr/include).
find_path(SWP_EIGEN3_INCLUDE_DIR Eigen/Core
  PATHS /usr/include/eigen3 /usr/local/include/eigen3
  NO_CMAKE_FIND_ROOT_PATH NO_DEFAULT_PATH)
if(NOT SWP_EIGEN3_INCLUDE_DIR)
  message(FATAL_ERROR "Eigen 3 headers not found; set SWP_EIGEN3_INCLUDE_DIR")
endif()

# The float core the C API calls: every source of src/core (the core
# target's own glob: the core is freestanding, its model construction in the
# working scalar).
file(GLOB SWP_CORE_SOURCES ${SWP_ROOT}/src/core/*.cpp)
add_library(swashplate_fw STATIC ${SWP_ROOT}/bindings/c/swashplate_c.cpp ${SWP_CORE_SOURCES})
# The core's headers and Eigen's settings are PUBLIC: a C++ program over the
# core (the bench program, m4bench/) must see the same Eigen layout.
target_include_directories(swashplate_fw PUBLIC ${SWP_ROOT}/bindings/c ${SWP_ROOT}/include)
target_include_directories(swashplate_fw SYSTEM PUBLIC ${SWP_EIGEN3_INCLUDE_DIR})
# Eigen freestanding: fixed-size types only (EIGEN_NO_MALLOC turns any heap
# use into an assertion), no iostream, scalar code paths (the M4 has no SIMD
# unit Eigen knows), no static over-alignment.
target_compile_definitions(swashplate_fw PUBLIC
  EIGEN_NO_MALLOC EIGEN_NO_IO EIGEN_DONT_VECTORIZE EIGEN_MAX_STATIC_ALIGN_BYTES=0)
target_compile_options(swashplate_fw PRIVATE -Wall -Wextra -Wdouble-promotion)

# The demonstration firmware: the whole API in a loop, and the mixer alone.
foreach(flavour full mix_only)
  add_executable(swashplate_fw_${flavour}.elf main.c)
  target_link_libraries(swashplate_fw_${flavour}.elf PRIVATE swashplate_fw m)
  set_target_properties(swashplate_fw_${flavour}.elf PROPERTIES LINKER_LANGUAGE CXX)
  target_link_options(swashplate_fw_${flavour}.elf PRIVATE
    -Wl,-Map=${CMAKE_CURRENT_BINARY_DIR}/swashplate_fw_${flavour}.map)
  target_compile_options(swashplate_fw_${flavour}.elf PRIVATE -Wall -Wextra -pedantic)
endforeach()
target_compile_definitions(swashplate_fw_mix_only.elf PRIVATE SWP_FW_MIX_ONLY)

# The bench program for QEMU's mps2-an386 (scripts/bench-m4), when the
# generated inputs and expected results are given.
set(SWP_M4BENCH_DATA "" CACHE FILEPATH "m4bench_data.cpp from m4bench_generate (empty: no bench program)")
if(SWP_M4BENCH_DATA)
  add_subdirectory(m4bench)
endif()

# The effective flags, for the bench's report (scripts/bench-m4).
file(WRITE ${CMAKE_BINARY_DIR}/firmware_flags.txt "${SWP_FW_FLAGS}\n")
