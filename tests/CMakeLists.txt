# Every test of the project, one folder per layer or interface, one binary
# per concept (README.md "Tests"):
#   core/ io/ analysis/ reference/   GoogleTest, one test_<concept>.cpp each
#   c/                               the C API, as strict C99
#   cli/                             the swash command line, black-box (Python)
#   python/                          the Python package (pytest; bindings/python adds it)
#   fuzz/                            libFuzzer targets (their own clang build, scripts/fuzz)
#   support/                         shared helpers (allocation counter, finite differences, ...)
find_package(GTest REQUIRED)
include(GoogleTest)
find_package(Python COMPONENTS Interpreter REQUIRED)

add_library(swashplate_test_support STATIC support/alloc_counter.cpp)
target_include_directories(swashplate_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# The core and io tests need nothing else; the analysis tests add their layer
# below (so a layer that does not build yet does not hold the others back).
target_link_libraries(swashplate_test_support PUBLIC swashplate_core swashplate_io GTest::gtest GTest::gtest_main)

# The shared test headers with the core alone (no io, no analysis): what the
# reference tests need, since they check the core against Simbody.
add_library(swashplate_test_headers INTERFACE)
target_include_directories(swashplate_test_headers INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(swashplate_test_headers INTERFACE swashplate::core GTest::gtest GTest::gtest_main)

# SWASHPLATE_NO_SKIP=1 turns a GTEST_SKIP into a failure (docs/testing.md):
# one object, linked into every GoogleTest binary (its listener registers
# itself before main).
add_library(swashplate_no_skip OBJECT support/no_skip.cpp)
target_link_libraries(swashplate_no_skip PRIVATE GTest::gtest)

# swashplate_add_tests(DIR [SUPPORT lib] [libs...]): one GoogleTest binary per
# DIR/test_*.cpp, linked with the support library (swashplate_test_support
# unless SUPPORT says otherwise) and the libs.
function(swashplate_add_tests dir)
  cmake_parse_arguments(ARG "" "SUPPORT" "" ${ARGN})
  if(NOT ARG_SUPPORT)
    set(ARG_SUPPORT swashplate_test_support)
  endif()
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/test_*.cpp)
  foreach(src IN LISTS sources)
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    target_link_libraries(${name} PRIVATE swashplate_no_skip ${ARG_SUPPORT} ${ARG_UNPARSED_ARGUMENTS})
    target_compile_options(${name} PRIVATE -Wall -Wextra)
    target_compile_definitions(${name} PRIVATE SWASHPLATE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "unit;${dir}")
  endforeach()
endfunction()

swashplate_add_tests(core)
swashplate_add_tests(io)
swashplate_add_tests(stacks swashplate_stacks)
swashplate_add_tests(analysis swashplate_analysis)
if(TARGET swashplate_reference)
  # (swashplate_io for the named templates that tests/support/mechanisms.hpp adds.)
  swashplate_add_tests(reference SUPPORT swashplate_test_headers swashplate_reference swashplate_io)
elseif(NOT Simbody_FOUND)
  # Not found (rather than switched off, as the sanitizer build does): build.left_out names it.
  set_property(GLOBAL APPEND PROPERTY SWASHPLATE_LEFT_OUT "test_reference=Simbody not found (libsimbody-dev)")
endif()

# The listener above on a binary that really skips (docs/testing.md).
add_executable(no_skip_probe support/no_skip_probe.cpp)
target_link_libraries(no_skip_probe PRIVATE swashplate_no_skip GTest::gtest GTest::gtest_main)
add_test(NAME build.no_skip
         COMMAND ${Python_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/support/check_no_skip.py $<TARGET_FILE:no_skip_probe>)
set_tests_properties(build.no_skip PROPERTIES LABELS unit)

# The measured numbers of docs/flight.md (not a check: prints JSON).
add_executable(flight_report analysis/flight_report.cpp)
target_link_libraries(flight_report PRIVATE swashplate::swashplate)
add_test(NAME flight_report COMMAND flight_report)
set_tests_properties(flight_report PROPERTIES LABELS report)

# The C API: test_capi.c is strict C99; test_capi_ref.cpp computes the same
# results with the C++ float core for comparison.
enable_language(C)
add_executable(test_capi c/test_capi.c c/test_capi_ref.cpp)
set_source_files_properties(c/test_capi.c PROPERTIES COMPILE_OPTIONS "-std=c99;-Wall;-Wextra;-pedantic;-Werror")
set_target_properties(test_capi PROPERTIES LINKER_LANGUAGE CXX C_STANDARD 99 C_EXTENSIONS OFF)
target_link_libraries(test_capi PRIVATE swashplate::c swashplate_io m)
add_test(NAME c.api COMMAND test_capi)
set_tests_properties(c.api PROPERTIES LABELS "unit;c")

# Command line and install/package tests.
add_subdirectory(cli)

# The MJCF export run by MuJoCo (Debian's libmujoco-dev), when it is installed.
# The header and library are found directly: Debian's mujocoConfig.cmake names
# an include directory (libqhull_r) that the package does not install.
find_path(SWASHPLATE_MUJOCO_INCLUDE mujoco/mujoco.h)
find_library(SWASHPLATE_MUJOCO_LIBRARY mujoco)
if(SWASHPLATE_MUJOCO_INCLUDE AND SWASHPLATE_MUJOCO_LIBRARY)
  add_executable(test_mjcf_mujoco io/mjcf_mujoco.cpp)
  target_include_directories(test_mjcf_mujoco SYSTEM PRIVATE ${SWASHPLATE_MUJOCO_INCLUDE})
  target_link_libraries(test_mjcf_mujoco PRIVATE swashplate_no_skip swashplate_test_support swashplate_analysis ${SWASHPLATE_MUJOCO_LIBRARY})
  target_compile_options(test_mjcf_mujoco PRIVATE -Wall -Wextra)
  target_compile_definitions(test_mjcf_mujoco PRIVATE SWASHPLATE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(test_mjcf_mujoco DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "unit;io;mujoco")
  message(STATUS "swashplate: MJCF test with MuJoCo (${SWASHPLATE_MUJOCO_LIBRARY})")
else()
  message(STATUS "swashplate: MuJoCo not found, the MJCF test is left out (install libmujoco-dev; build.left_out says so)")
  if(NOT SWASHPLATE_SANITIZE)  # scripts/test-sanitizers leaves MuJoCo out on purpose
    set_property(GLOBAL APPEND PROPERTY SWASHPLATE_LEFT_OUT "test_mjcf_mujoco=MuJoCo not found (libmujoco-dev)")
  endif()
endif()

# scripts/mutants (docs/testing.md): its table still applies to the code (a
# mutant whose old text moved is named); the mutation run itself is not part
# of ctest (about an hour).
add_test(NAME mutants.list
         COMMAND ${Python_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/mutants --list --min-applying 40)
set_tests_properties(mutants.list PROPERTIES LABELS unit)
# Its parsers of ctest's and pytest's failure lines and its reading of the build's interpreter.
add_test(NAME mutants.self_test COMMAND ${Python_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/mutants --self-test)
set_tests_properties(mutants.self_test PROPERTIES LABELS unit)
