# Numbered examples: each directory does one thing twice, in C++ (main.cpp)
# and in Python (main.py); both print JSON lines. ctest runs them
# (example.<name>) and, with the Python module, checks that the two agree to
# 1e-12 (compare.py), so neither can rot. examples/consumer is a separate
# project built against an installed swashplate (tests/cli).
set(SWASHPLATE_EXAMPLES 01_mixer 02_forward 03_loads)

foreach(ex IN LISTS SWASHPLATE_EXAMPLES)
  add_executable(example_${ex} ${ex}/main.cpp)
  target_link_libraries(example_${ex} PRIVATE swashplate::swashplate)
  target_compile_options(example_${ex} PRIVATE -Wall -Wextra -Wpedantic)
  set_target_properties(example_${ex} PROPERTIES OUTPUT_NAME ${ex} RUNTIME_OUTPUT_DIRECTORY
                        ${CMAKE_CURRENT_BINARY_DIR}/${ex})
  if(SWASHPLATE_BUILD_TESTS)
    if(SWASHPLATE_PYTHON)
      add_test(NAME example.${ex}
               COMMAND ${Python_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/compare.py $<TARGET_FILE:example_${ex}>
                       ${CMAKE_CURRENT_SOURCE_DIR}/${ex}/main.py)
      set_tests_properties(example.${ex} PROPERTIES ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python"
                                                    LABELS example)
    else()
      add_test(NAME example.${ex} COMMAND example_${ex})
      set_tests_properties(example.${ex} PROPERTIES LABELS example)
    endif()
  endif()
endforeach()
