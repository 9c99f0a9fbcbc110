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

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)
find_package(tomlplusplus 3 REQUIRED)

# toml++ is compiled into src/params_file.cpp alone, header-only and without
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
# The real-time core: templated on the scalar, explicitly instantiated for
# double and float in src/, no heap allocation, no exceptions.
add_library(swashplate
  src/status.cpp
  src/describe.cpp
  src/params.cpp
  src/model.cpp
  src/tilt.cpp
  src/nr_kinematics.cpp
  src/nr_direct.cpp
  src/assembly_modes.cpp
  src/r_kinematics.cpp
  src/mixer.cpp
  src/dynamics.cpp
  src/scenario.cpp
  # issue 8, for flight controllers
  src/kinematic_model.cpp
  src/limiter.cpp
  src/linear_mixer.cpp
  src/pitch_curve.cpp
  src/mixer_comparison.cpp
  src/workspace.cpp
  src/servo_sizing.cpp
  src/params_schema.cpp
  src/params_file.cpp
  src/parse.cpp
)
add_library(swashplate::swashplate ALIAS swashplate)
target_include_directories(swashplate PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(swashplate PUBLIC Eigen3::Eigen Threads::Threads PRIVATE $<BUILD_INTERFACE:swashplate_toml>)
target_compile_features(swashplate PUBLIC cxx_std_20)
# -fno-math-errno: the core never reads errno, so sqrt and friends inline
# without their errno fallback path.
target_compile_options(swashplate PRIVATE -Wall -Wextra -Wpedantic -fno-math-errno)
set_target_properties(swashplate PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})

# ---------------------------------------------------------------- Simbody reference
# An independent multibody model of the mechanism (issue 4), for the tests and
# comparisons only: not installed, not part of the real-time core.
find_package(Simbody CONFIG QUIET)
include(CMakeDependentOption)
cmake_dependent_option(SWASHPLATE_WITH_SIMBODY "Build the Simbody reference model (swashplate_reference)" ON
                       "Simbody_FOUND" OFF)
if(SWASHPLATE_WITH_SIMBODY)
  # It reads only swashplate::Params (a plain header), so it does not link the
  # core library: nothing of the project's kinematics can leak into it.
  # Simbody 3.7's index types make operator== ambiguous under C++20's
  # reversed candidates, so this one target is compiled as C++17.
  add_library(swashplate_reference src/reference/simbody_mechanism.cpp)
  target_include_directories(swashplate_reference PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
  target_include_directories(swashplate_reference SYSTEM PRIVATE ${Simbody_INCLUDE_DIR})
  target_link_libraries(swashplate_reference PRIVATE ${Simbody_LIBRARIES})
  set_target_properties(swashplate_reference PROPERTIES CXX_STANDARD 17)
  target_compile_options(swashplate_reference PRIVATE -Wall -Wextra)
  # Debian's Simbody is built without NDEBUG and its headers change with it
  # (a State copy crashes when mixed): compile what includes them with -UNDEBUG.
  set_source_files_properties(src/reference/simbody_mechanism.cpp PROPERTIES COMPILE_OPTIONS -UNDEBUG)
  message(STATUS "swashplate: Simbody ${Simbody_VERSION} reference model enabled")
endif()

# ---------------------------------------------------------------- install + package
install(TARGETS swashplate EXPORT swashplateTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# reference.hpp belongs to swashplate_reference (Simbody, tests only), which is not installed.
install(DIRECTORY include/swashplate DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
        PATTERN "reference.hpp" EXCLUDE)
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
  add_subdirectory(fuzz)
endif()

# ---------------------------------------------------------------- tests
if(SWASHPLATE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
  # The Cortex-M4F cross build of the C API (firmware/), when the toolchain is there.
  find_program(SWASHPLATE_ARM_GXX arm-none-eabi-g++)
  if(SWASHPLATE_ARM_GXX)
    add_test(NAME firmware_cross_build
             COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/scripts/firmware-build ${CMAKE_CURRENT_BINARY_DIR}/build-arm)
    set_tests_properties(firmware_cross_build PROPERTIES LABELS firmware TIMEOUT 600)
  endif()
endif()

# ---------------------------------------------------------------- Python module
# pybind11 module `swashplate` (python/, docs/python.md), built into
# build/python/swashplate/ and installed under SWASHPLATE_PYTHON_INSTALL_DIR.
# -DSWASHPLATE_PYTHON=OFF skips even looking for Python and pybind11 (the fuzz
# and sanitizer builds do).
option(SWASHPLATE_PYTHON "Build the Python module (pybind11) when Python and pybind11 are found" ON)
if(SWASHPLATE_PYTHON)
  find_package(Python 3.8 COMPONENTS Interpreter Development.Module NumPy QUIET)
  find_package(pybind11 CONFIG QUIET)
  if(Python_FOUND AND pybind11_FOUND)
    add_subdirectory(python)
  else()
    message(STATUS "swashplate: Python module not built (Python ${Python_FOUND}, pybind11 ${pybind11_FOUND})")
    set(SWASHPLATE_PYTHON OFF)
  endif()
endif()

# ---------------------------------------------------------------- examples
# Numbered C++/Python pairs (examples/0*), built and compared by ctest.
option(SWASHPLATE_BUILD_EXAMPLES "Build the numbered examples" ON)
if(SWASHPLATE_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
