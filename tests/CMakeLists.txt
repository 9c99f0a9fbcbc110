find_package(GTest REQUIRED)
include(GoogleTest)

# One test binary per concern, beside the source it checks (MuJoCo-style).
add_library(swashplate_test_support STATIC support/alloc_counter.cpp)
target_include_directories(swashplate_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(swashplate_test_support PUBLIC swashplate::swashplate GTest::gtest GTest::gtest_main)

function(swashplate_add_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE swashplate_test_support)
  target_compile_options(${name} PRIVATE -Wall -Wextra)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
endfunction()

swashplate_add_test(test_params test_params.cpp)
swashplate_add_test(test_nr_kinematics test_nr_kinematics.cpp)
swashplate_add_test(test_r_kinematics test_r_kinematics.cpp)
swashplate_add_test(test_mixer test_mixer.cpp)
swashplate_add_test(test_nr_direct test_nr_direct.cpp)
swashplate_add_test(test_realtime test_realtime.cpp)
swashplate_add_test(test_dynamics test_dynamics.cpp)
swashplate_add_test(test_params_file test_params_file.cpp)
swashplate_add_test(test_parse test_parse.cpp)
swashplate_add_test(test_core_regressions test_core_regressions.cpp)
# test_params_file checks that docs/params.md shows the current template.
target_compile_definitions(test_params_file PRIVATE SWASHPLATE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

swashplate_add_test(test_flight test_flight.cpp)
swashplate_add_test(test_servo_sizing test_servo_sizing.cpp)

# The measured numbers of docs/flight.md (not a check: prints JSON).
add_executable(flight_report flight_report.cpp)
target_link_libraries(flight_report PRIVATE swashplate::swashplate)
add_test(NAME flight_report COMMAND flight_report)
set_tests_properties(flight_report PROPERTIES LABELS report)

swashplate_add_test(test_batch test_batch.cpp)

# Command line and install/package tests.
add_subdirectory(cli)

# The Simbody reference (issue 4): only when it is built.
if(TARGET swashplate_reference)
  swashplate_add_test(test_reference test_reference.cpp)
  target_link_libraries(test_reference PRIVATE swashplate_reference)
endif()
