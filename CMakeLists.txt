cmake_minimum_required(VERSION 3.25)
project(swashplate VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Exact kinematics and inverse dynamics of the flybar-less swashplate")

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(SWASHPLATE_BUILD_TESTS "Build the tests" ON)
option(SWASHPLATE_BUILD_TOOLS "Build the swash command line" ON)
option(SWASHPLATE_BUILD_BENCH "Build the benchmarks (not run by the tests)" ON)

option(SWASHPLATE_FUZZ "Build the libFuzzer targets in fuzz/ (clang only; see scripts/fuzz)" OFF)

# Sanitizer build (scripts/test-sanitizers): e.g. -DSWASHPLATE_SANITIZE=address,undefined.
# Everything built here is instrumented, no report is recoverable (a finding
# aborts the process, so a test fails), and the library carries the option in
# its link interface: a program linking an instrumented libswashplate needs
# the sanitizer runtimes (the install test's consumer does).
set(SWASHPLATE_SANITIZE "" CACHE STRING "Comma-separated -fsanitize= list for every target (empty: none)")
if(SWASHPLATE_SANITIZE)
  if(SWASHPLATE_FUZZ)
    message(FATAL_ERROR "SWASHPLATE_SANITIZE and SWASHPLATE_FUZZ are separate builds (the fuzz build has its own sanitizers)")
  endif()
  add_compile_options(-fsanitize=${SWASHPLATE_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all -g)
  add_link_options(-fsanitize=${SWASHPLATE_SANITIZE})
  message(STATUS "swashplate: sanitizers ${SWASHPLATE_SANITIZE}")
endif()

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)
find_package(tomlplusplus 3 REQUIRED)
# Ceres: the regularised nonlinear least squares of calibration (src/analysis
# only; the core and the C API never see it). Required: a build without it
# fails here instead of leaving `swash calibrate` out.
find_package(Ceres 2 QUIET)
if(NOT Ceres_FOUND)
  message(FATAL_ERROR "swashplate needs Ceres (Debian: libceres-dev, see scripts/setup-deps) for calibration "
                      "(src/analysis/calibration.cpp)")
endif()

# toml++ is compiled into src/io/params_file.cpp alone, header-only and without
# exceptions, instead of linking Debian's libtomlplusplus.so:
#  - that .so is built with exceptions (toml::v3::ex ABI), so the non-throwing
#    parser API does not exist in it;
#  - a static libswashplate that links it PRIVATE still exports it as a
#    link dependency, so every consumer would need toml++ installed;
#  - the fuzz build instruments the parser together with our reader.
# Only its include directory is borrowed from the imported target, and only in
# the build tree: the exported swashplate::swashplate knows nothing of toml++.
get_target_property(SWASHPLATE_TOML_INCLUDE tomlplusplus::tomlplusplus INTERFACE_INCLUDE_DIRECTORIES)
add_library(swashplate_toml INTERFACE)
target_include_directories(swashplate_toml SYSTEM INTERFACE ${SWASHPLATE_TOML_INCLUDE})
target_compile_definitions(swashplate_toml INTERFACE TOML_HEADER_ONLY=1 TOML_EXCEPTIONS=0)

if(SWASHPLATE_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "SWASHPLATE_FUZZ needs clang (libFuzzer): configure with CXX=clang++-14, see scripts/fuzz")
  endif()
  # Everything, the library included, gets coverage instrumentation and the
  # sanitizers; only the fuzz targets link libFuzzer's main (fuzz/CMakeLists.txt).
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()

# ---------------------------------------------------------------- the library
# The layers, in their one order (README.md "Library layout"), each its own
# target and folder, each linking only the ones before it:
#   core -> stacks -> analysis -> io -> tools and bindings
#   swashplate::core      src/core, include/swashplate/core: the real-time
#                         core, templated on the scalar, no heap, no exceptions
#   swashplate::stacks    src/stacks: the flight stacks, one header and source
#                         each (law, parameter table, text, setup); links core
#   swashplate::analysis  src/analysis: offline sweeps, workspace, servo sizing,
#                         mixer comparison, scenarios, commanded motions, stack
#                         fitting, correction maps, the one thread pool; links
#                         core and stacks; failures are a Status
#   swashplate::io        src/io: the text formats (parameter files and their
#                         schema, command histories, MJCF), numbers as text,
#                         status descriptions (the edges: strings, exceptions allowed)
#   swashplate::c         bindings/c: the C API over the float core
#   swashplate::swashplate  all of the C++ layers (what most programs link)
# tools/ (swash) and bindings/ link the layers; nothing links them.
set(SWASHPLATE_WARNINGS -Wall -Wextra -Wpedantic)
add_subdirectory(src/core)
add_subdirectory(src/stacks)
add_subdirectory(src/analysis)
add_subdirectory(src/io)

add_library(swashplate INTERFACE)
add_library(swashplate::swashplate ALIAS swashplate)
target_link_libraries(swashplate INTERFACE swashplate_core swashplate_io swashplate_stacks swashplate_analysis)

# ---------------------------------------------------------------- Simbody reference
# An independent multibody model of the mechanism, for the tests and
# comparisons only: not installed, not part of the library (src/reference).
find_package(Simbody CONFIG QUIET)
include(CMakeDependentOption)
cmake_dependent_option(SWASHPLATE_WITH_SIMBODY "Build the Simbody reference model (swashplate_reference)" ON
                       "Simbody_FOUND" OFF)
if(SWASHPLATE_WITH_SIMBODY)
  add_subdirectory(src/reference)
endif()

# ---------------------------------------------------------------- C API
add_subdirectory(bindings/c)

# ---------------------------------------------------------------- install + package
install(TARGETS swashplate swashplate_core swashplate_io swashplate_stacks swashplate_analysis EXPORT swashplateTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# The library's public headers; the Simbody reference's are not installed.
install(DIRECTORY include/swashplate DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
        PATTERN "reference" EXCLUDE)
install(EXPORT swashplateTargets NAMESPACE swashplate::
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/swashplate)
configure_package_config_file(cmake/swashplateConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/swashplateConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/swashplate)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/swashplateConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/swashplateConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/swashplateConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/swashplate)

# ---------------------------------------------------------------- command line
if(SWASHPLATE_BUILD_TOOLS)
  add_subdirectory(tools)
endif()

# ---------------------------------------------------------------- benchmarks
if(SWASHPLATE_BUILD_BENCH)
  add_subdirectory(bench)
endif()

# ---------------------------------------------------------------- fuzzing
if(SWASHPLATE_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

# ---------------------------------------------------------------- tests
if(SWASHPLATE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
  # The Cortex-M4F cross build of the C API (firmware/), when the toolchain is there.
  # Not in a sanitizer build: it is its own toolchain's build, the same as in the normal one.
  find_program(SWASHPLATE_ARM_GXX arm-none-eabi-g++)
  if(SWASHPLATE_ARM_GXX AND NOT SWASHPLATE_SANITIZE)
    add_test(NAME firmware_cross_build
             COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tests/cli/check_firmware_sizes.py ${CMAKE_CURRENT_SOURCE_DIR}
                     ${CMAKE_CURRENT_BINARY_DIR}/build-arm)
    set_tests_properties(firmware_cross_build PROPERTIES LABELS firmware TIMEOUT 600)
  elseif(NOT SWASHPLATE_SANITIZE)
    set_property(GLOBAL APPEND PROPERTY SWASHPLATE_LEFT_OUT "firmware_cross_build=arm-none-eabi-g++ not found")
  endif()
endif()

# ---------------------------------------------------------------- Python module
# pybind11 module `swashplate` (bindings/python/, docs/python.md), built into
# build/python/swashplate/ and installed under SWASHPLATE_PYTHON_INSTALL_DIR.
# -DSWASHPLATE_PYTHON=OFF skips even looking for Python and pybind11 (the fuzz
# and sanitizer builds do).
option(SWASHPLATE_PYTHON "Build the Python module (pybind11) when Python and pybind11 are found" ON)
if(SWASHPLATE_PYTHON)
  find_package(Python 3.8 COMPONENTS Interpreter Development.Module NumPy QUIET)
  find_package(pybind11 CONFIG QUIET)
  if(Python_FOUND AND pybind11_FOUND)
    add_subdirectory(bindings/python)
  else()
    message(STATUS "swashplate: Python module not built (Python ${Python_FOUND}, pybind11 ${pybind11_FOUND})")
    set_property(GLOBAL APPEND PROPERTY SWASHPLATE_LEFT_OUT "pytest=the Python module is not built (pybind11 or NumPy missing)")
    set(SWASHPLATE_PYTHON OFF)
  endif()
endif()

# ---------------------------------------------------------------- examples
# Numbered C++/Python pairs (examples/0*), built and compared by ctest.
option(SWASHPLATE_BUILD_EXAMPLES "Build the numbered examples" ON)
if(SWASHPLATE_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()

# ---------------------------------------------------------------- what the tests left out
# Every optional test that this configuration could not build (MuJoCo,
# Simbody, the Python module, the Cortex-M4F toolchain) is named by the test
# build.left_out: ctest reports it as skipped, and as a failure under
# SWASHPLATE_NO_SKIP=1 (scripts/test; docs/testing.md).
if(SWASHPLATE_BUILD_TESTS)
  get_property(_swashplate_left_out GLOBAL PROPERTY SWASHPLATE_LEFT_OUT)
  if(NOT SWASHPLATE_BUILD_TOOLS)
    list(APPEND _swashplate_left_out "cli=SWASHPLATE_BUILD_TOOLS=OFF")
  endif()
  set(_swashplate_python3 ${Python_EXECUTABLE})
  if(NOT _swashplate_python3)
    set(_swashplate_python3 python3)
  endif()
  add_test(NAME build.left_out
           COMMAND ${_swashplate_python3} ${PROJECT_SOURCE_DIR}/tests/support/left_out.py ${_swashplate_left_out})
  set_tests_properties(build.left_out PROPERTIES SKIP_RETURN_CODE 77 LABELS unit)
endif()
