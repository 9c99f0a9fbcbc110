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
swashplate_add_test(test_batch test_batch.cpp)

# Command line and install/package tests.
add_subdirectory(cli)

# The Simbody reference (issue 4): only when it is built.
if(TARGET swashplate_reference)
  swashplate_add_test(test_reference test_reference.cpp)
  target_link_libraries(test_reference PRIVATE swashplate_reference)
endif()
