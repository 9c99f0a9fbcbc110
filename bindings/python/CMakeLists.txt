# The Python package `swashplate` (docs/python.md): the compiled extension
# _swashplate (and _reference, when the Simbody reference target exists) plus
# the pure-Python files of python/swashplate/, assembled in
# build/python/swashplate/ so that PYTHONPATH=build/python imports it.
set(SWASHPLATE_PY_PACKAGE_DIR ${PROJECT_BINARY_DIR}/python/swashplate)

execute_process(
  COMMAND ${Python_EXECUTABLE} -c
          "import os, sysconfig; v = {'platbase': '/P', 'base': '/P'}; print(os.path.relpath(sysconfig.get_path('platlib', 'posix_prefix', vars=v), '/P'))"
  OUTPUT_VARIABLE _swashplate_py_site OUTPUT_STRIP_TRAILING_WHITESPACE)
if(NOT _swashplate_py_site)
  set(_swashplate_py_site "${CMAKE_INSTALL_LIBDIR}/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/site-packages")
endif()
set(SWASHPLATE_PYTHON_INSTALL_DIR "${_swashplate_py_site}" CACHE STRING
    "Where the swashplate Python package is installed, relative to CMAKE_INSTALL_PREFIX")

# ---------------------------------------------------------------- extension
# NO_EXTRAS: no LTO (it triples the link time on a shared 2-core machine) and no strip.
pybind11_add_module(_swashplate MODULE NO_EXTRAS
  src/module.cpp
  src/common.cpp
  src/bind_params.cpp
  src/expose_plate_kinematics.cpp
  src/expose_direct_kinematics.cpp
  src/expose_rotor_kinematics.cpp
  src/expose_mixer.cpp
  src/expose_linear_mixer.cpp
  src/expose_tilt.cpp
  src/bind_dynamics.cpp
  src/bind_flight.cpp
  src/bind_points.cpp
  src/bind_tolerance.cpp
)
target_link_libraries(_swashplate PRIVATE swashplate::swashplate)
target_compile_options(_swashplate PRIVATE -Wall -Wextra)
target_compile_definitions(_swashplate PRIVATE SWASHPLATE_VERSION_STRING="${PROJECT_VERSION}")
set_target_properties(_swashplate PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${SWASHPLATE_PY_PACKAGE_DIR})

# The Simbody reference (another branch, target swashplate_reference): bound as
# a second extension so that the main module never depends on Simbody.
set(SWASHPLATE_PY_EXTENSIONS _swashplate)
if(TARGET swashplate_reference)
  pybind11_add_module(_reference MODULE NO_EXTRAS src/bind_reference.cpp src/common.cpp)
  target_link_libraries(_reference PRIVATE swashplate_reference swashplate::swashplate)
  target_compile_options(_reference PRIVATE -Wall -Wextra)
  set_target_properties(_reference PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${SWASHPLATE_PY_PACKAGE_DIR})
  list(APPEND SWASHPLATE_PY_EXTENSIONS _reference)
  message(STATUS "swashplate: Python module with the Simbody reference (swashplate.reference)")
endif()

# A shared libswashplate is found next to the installed package.
file(RELATIVE_PATH _swashplate_py_rpath
     ${CMAKE_INSTALL_PREFIX}/${SWASHPLATE_PYTHON_INSTALL_DIR}/swashplate
     ${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_LIBDIR})
set_target_properties(${SWASHPLATE_PY_EXTENSIONS} PROPERTIES INSTALL_RPATH "$ORIGIN/${_swashplate_py_rpath}")

# swash --plot and swash figures run this package (tools/python_module.hpp):
# from the build tree when swash is the build tree's, else from the install,
# found relative to the installed swash.
if(TARGET swash)
  file(RELATIVE_PATH _swash_python_from_bindir
       ${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_BINDIR}
       ${CMAKE_INSTALL_PREFIX}/${SWASHPLATE_PYTHON_INSTALL_DIR})
  target_compile_definitions(swash PRIVATE
    SWASH_PYTHON_BUILD_DIR="${PROJECT_BINARY_DIR}/python"
    SWASH_BUILD_TREE="${PROJECT_BINARY_DIR}"
    SWASH_PYTHON_INSTALL_DIR="${CMAKE_INSTALL_PREFIX}/${SWASHPLATE_PYTHON_INSTALL_DIR}"
    SWASH_PYTHON_FROM_BINDIR="${_swash_python_from_bindir}")
endif()

# ---------------------------------------------------------------- pure Python
set(SWASHPLATE_PY_FILES
  __init__.py
  __init__.pyi
  _swashplate.pyi
  _reference.pyi
  reference.py
  figures.py
  flight_plots.py
  drawing.py
  py.typed
)
set(_swashplate_py_outputs)
foreach(f IN LISTS SWASHPLATE_PY_FILES)
  add_custom_command(
    OUTPUT ${SWASHPLATE_PY_PACKAGE_DIR}/${f}
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/swashplate/${f}
            ${SWASHPLATE_PY_PACKAGE_DIR}/${f}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/swashplate/${f}
    COMMENT "swashplate/${f}" VERBATIM)
  list(APPEND _swashplate_py_outputs ${SWASHPLATE_PY_PACKAGE_DIR}/${f})
endforeach()
add_custom_target(swashplate_python_files ALL DEPENDS ${_swashplate_py_outputs})
add_dependencies(_swashplate swashplate_python_files)

install(TARGETS ${SWASHPLATE_PY_EXTENSIONS} LIBRARY DESTINATION ${SWASHPLATE_PYTHON_INSTALL_DIR}/swashplate)
list(TRANSFORM SWASHPLATE_PY_FILES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/swashplate/ OUTPUT_VARIABLE _swashplate_py_sources)
install(FILES ${_swashplate_py_sources} DESTINATION ${SWASHPLATE_PYTHON_INSTALL_DIR}/swashplate)

# ---------------------------------------------------------------- tests
if(SWASHPLATE_BUILD_TESTS)
  set(_swashplate_py_env "PYTHONPATH=${PROJECT_BINARY_DIR}/python" "MPLBACKEND=Agg" "PYTHONDONTWRITEBYTECODE=1")
  # What tests/python compares the module with (each skipped when not built):
  # swash and flight_report (test_flight.py, test_error_table.py), and the C
  # API's static libraries with the compilers (test_error_table.py compiles a
  # tiny C program against swashplate.h).
  set(_swashplate_pytest_env ${_swashplate_py_env}
      "SWASHPLATE_C_COMPILER=${CMAKE_C_COMPILER}" "SWASHPLATE_CXX_COMPILER=${CMAKE_CXX_COMPILER}"
      "SWASHPLATE_C_LIBS=$<TARGET_FILE:swashplate_c>:$<TARGET_FILE:swashplate_core>")
  if(TARGET swash)
    list(APPEND _swashplate_pytest_env "SWASHPLATE_SWASH=$<TARGET_FILE:swash>")
  endif()
  if(TARGET flight_report)
    list(APPEND _swashplate_pytest_env "SWASHPLATE_FLIGHT_REPORT=$<TARGET_FILE:flight_report>")
  endif()
  add_test(NAME pytest
           COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/tests/python)
  # The paper's Figures 7-11, written into a temporary directory and checked.
  add_test(NAME figures
           COMMAND ${Python_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/python/check_figures.py)
  set_tests_properties(figures PROPERTIES ENVIRONMENT "${_swashplate_py_env}" LABELS python)
  set_tests_properties(pytest PROPERTIES ENVIRONMENT "${_swashplate_pytest_env}" LABELS python)
  # cmake --install into a scratch prefix, then import from there only.
  add_test(NAME python.install
           COMMAND ${Python_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/python/check_install.py ${CMAKE_COMMAND}
                   ${PROJECT_BINARY_DIR} ${SWASHPLATE_PYTHON_INSTALL_DIR})
  set_tests_properties(python.install PROPERTIES LABELS "python;install" TIMEOUT 300)
endif()
