# Install test: install the build tree into a scratch prefix, build the
# examples/consumer project against that prefix only, run it, and check that
# it prints the same servo angles as the installed `swash ik`.
#
# Run by ctest as: cmake -DBUILD_DIR=.. -DSOURCE_DIR=.. -DWORK_DIR=.. -DLIBDIR=..
#                        -DBINDIR=.. -DCXX=.. -P install_consumer.cmake
foreach(var BUILD_DIR SOURCE_DIR WORK_DIR LIBDIR BINDIR CXX)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "install_consumer.cmake: -D${var}=... is required")
  endif()
endforeach()

set(prefix "${WORK_DIR}/prefix")
set(consumer_build "${WORK_DIR}/consumer-build")
file(REMOVE_RECURSE "${WORK_DIR}")
file(MAKE_DIRECTORY "${WORK_DIR}")

# Run a command; stop the test with its output if it fails.
function(step what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed (${rc}):\n${ARGN}\n--- stdout\n${out}\n--- stderr\n${err}")
  endif()
  set(step_output "${out}" PARENT_SCOPE)
endfunction()

step("install" ${CMAKE_COMMAND} --install "${BUILD_DIR}" --prefix "${prefix}")

foreach(f include/swashplate/core/mixer.hpp
          ${LIBDIR}/cmake/swashplate/swashplateConfig.cmake
          ${LIBDIR}/cmake/swashplate/swashplateConfigVersion.cmake
          ${LIBDIR}/cmake/swashplate/swashplateTargets.cmake
          ${BINDIR}/swash)
  if(NOT EXISTS "${prefix}/${f}")
    message(FATAL_ERROR "not installed: ${prefix}/${f}")
  endif()
endforeach()

# The package registry and system prefixes could hide a broken install by
# finding another swashplate: look only in the scratch prefix.
step("configure consumer" ${CMAKE_COMMAND} -S "${SOURCE_DIR}/examples/consumer" -B "${consumer_build}"
     -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER=${CXX}
     -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF)
file(STRINGS "${consumer_build}/CMakeCache.txt" found REGEX "^swashplate_DIR:")
string(REGEX REPLACE "^swashplate_DIR:[A-Z]+=" "" found "${found}")
file(REAL_PATH "${prefix}/${LIBDIR}/cmake/swashplate" expected)
file(REAL_PATH "${found}" found)
if(NOT found STREQUAL expected)
  message(FATAL_ERROR "the consumer found swashplate in '${found}', not in the scratch prefix '${expected}'")
endif()

step("build consumer" ${CMAKE_COMMAND} --build "${consumer_build}" -j2)
step("run consumer" "${consumer_build}/consumer" 0.1 0.05 -0.03)
string(STRIP "${step_output}" consumer_out)
if(NOT consumer_out MATCHES "^\\{\"phi\":\\[[-0-9.e]+,[-0-9.e]+,[-0-9.e]+\\]\\}$")
  message(FATAL_ERROR "consumer printed '${consumer_out}', not {\"phi\":[p1,p2,p3]}")
endif()

step("run installed swash" "${prefix}/${BINDIR}/swash" ik --collective 0.1 --az0 0.05 --az90 -0.03)
string(REGEX MATCH "\"phi\":\\[[^]]*\\]" swash_phi "${step_output}")
if(NOT "{${swash_phi}}" STREQUAL consumer_out)
  message(FATAL_ERROR "installed swash ik gives {${swash_phi}}, the consumer ${consumer_out}")
endif()
message(STATUS "consumer and installed swash agree: ${consumer_out}")
