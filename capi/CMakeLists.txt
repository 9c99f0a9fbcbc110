# The C API for firmware (swashplate.h): a static library over the float
# core, and its host test compiled as strict C99.
add_library(swashplate_c STATIC swashplate_c.cpp)
add_library(swashplate::swashplate_c ALIAS swashplate_c)
target_include_directories(swashplate_c PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(swashplate_c PUBLIC swashplate)
target_compile_options(swashplate_c PRIVATE -Wall -Wextra -Wpedantic)
install(TARGETS swashplate_c EXPORT swashplateTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(FILES swashplate.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

if(SWASHPLATE_BUILD_TESTS)
  enable_language(C)
  # test_capi.c is C99; test_capi_ref.cpp computes the same results with the
  # C++ float core for comparison.
  add_executable(test_capi test_capi.c test_capi_ref.cpp)
  set_source_files_properties(test_capi.c PROPERTIES COMPILE_OPTIONS "-std=c99;-Wall;-Wextra;-pedantic;-Werror")
  set_target_properties(test_capi PROPERTIES LINKER_LANGUAGE CXX C_STANDARD 99 C_EXTENSIONS OFF)
  target_link_libraries(test_capi PRIVATE swashplate_c m)
  add_test(NAME capi_host COMMAND test_capi)
  set_tests_properties(capi_host PROPERTIES LABELS unit)
endif()
