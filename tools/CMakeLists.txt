# The swash command line: one executable, one source file per command family
# (cmd_*.cpp), sharing the mechanism and exit codes (cli_common.*), the
# options bound to the library's structs (options.*) and the output module:
# JSON, CSV, reports in every format with --out and --plot, progress and
# atomic files (output.*).
find_package(CLI11 CONFIG REQUIRED)

add_executable(swash
  swash.cpp
  cli_common.cpp
  options.cpp
  output.cpp
  cmd_kinematics.cpp
  cmd_dynamics.cpp
  cmd_validate.cpp
  cmd_flight.cpp
  cmd_figures.cpp
  cmd_params.cpp
  cmd_stack.cpp
  stack_options.cpp
  cmd_draw.cpp
  cmd_tolerance.cpp
  python_module.cpp
)
target_link_libraries(swash PRIVATE swashplate::swashplate CLI11::CLI11)
# swash validate needs the Simbody reference; without it the command says so.
if(TARGET swashplate_reference)
  target_link_libraries(swash PRIVATE swashplate_reference)
  target_compile_definitions(swash PRIVATE SWASH_HAVE_REFERENCE=1)
endif()
target_compile_definitions(swash PRIVATE SWASH_VERSION="${PROJECT_VERSION}")
# --plot and `swash figures` run python3 -m swashplate.<module>
# (python_module.hpp): the interpreter the build was configured with; the
# package's locations are added by python/CMakeLists.txt when it is built.
if(Python_EXECUTABLE)
  set(_swash_python "${Python_EXECUTABLE}")
else()
  set(_swash_python "/usr/bin/python3")
endif()
target_compile_definitions(swash PRIVATE SWASH_PYTHON_EXECUTABLE="${_swash_python}")
target_compile_options(swash PRIVATE -Wall -Wextra -Wpedantic)
# Find libswashplate.so next to the installed tool when built shared.
set_target_properties(swash PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")

install(TARGETS swash RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
