# Tests of the swash command line and of the installed package.
find_package(Python COMPONENTS Interpreter REQUIRED)

if(TARGET swash)
  # The CLI contract of docs/cli.md, black-box: runs the built swash.
  add_test(NAME cli.swash
           COMMAND ${Python_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_swash.py $<TARGET_FILE:swash>)
  set_tests_properties(cli.swash PROPERTIES LABELS cli TIMEOUT 300)

  # id and simulate: contracts, bad input, atomic output (a killed run).
  add_test(NAME cli.dynamics
           COMMAND ${Python_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_dynamics_cli.py $<TARGET_FILE:swash>)
  set_tests_properties(cli.dynamics PROPERTIES LABELS cli TIMEOUT 300)

  # Bad input for every subcommand, table-driven: exit status, one stderr
  # line naming the cause, empty stdout, no crash; prints the case count.
  add_test(NAME cli.bad_input
           COMMAND ${Python_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_bad_input.py $<TARGET_FILE:swash>)
  set_tests_properties(cli.bad_input PROPERTIES LABELS cli TIMEOUT 900)

  # --out through links and to '-', I/O failures (exit 4: ulimit -f, /dev/full),
  # the progress rule.
  add_test(NAME cli.output
           COMMAND ${Python_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_output.py $<TARGET_FILE:swash>)
  set_tests_properties(cli.output PROPERTIES LABELS cli TIMEOUT 300)

  # compare-mixers, workspace, pitch-curve, servo-loads (--plot, --out) and
  # figures; the numbers against flight_report (docs/flight.md "Measured").
  add_test(NAME cli.flight
           COMMAND ${Python_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_flight_cli.py $<TARGET_FILE:swash>
                   $<TARGET_FILE:flight_report>)
  set_tests_properties(cli.flight PROPERTIES LABELS cli TIMEOUT 300)

  # draw, animate, export: the summaries, real PNG/SVG/GIF files and MJCF models,
  # bad input (exit 2), what the mechanism cannot (exit 3), files left as they were.
  add_test(NAME cli.draw
           COMMAND ${Python_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_draw_cli.py $<TARGET_FILE:swash>)
  set_tests_properties(cli.draw PROPERTIES LABELS cli TIMEOUT 600)

  # tolerance and calibrate: the reports, the readings CSV, a synthetic bench
  # recovered and its held-out readings predicted, outliers, bad input.
  add_test(NAME cli.tolerance
           COMMAND ${Python_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_tolerance_cli.py $<TARGET_FILE:swash>)
  set_tests_properties(cli.tolerance PROPERTIES LABELS cli TIMEOUT 300)

  # Every console block of README.md and docs/*.md is what this swash prints, byte for byte.
  add_test(NAME cli.docs
           COMMAND ${Python_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_docs.py $<TARGET_FILE:swash>
                   ${PROJECT_SOURCE_DIR}/README.md ${PROJECT_SOURCE_DIR}/docs)
  set_tests_properties(cli.docs PROPERTIES LABELS cli TIMEOUT 120)

  # README.md's and docs' figures that no console block prints, against swash's own measurement.
  add_test(NAME cli.doc_figures
           COMMAND ${Python_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_doc_figures.py $<TARGET_FILE:swash>
                   ${PROJECT_SOURCE_DIR})
  set_tests_properties(cli.doc_figures PROPERTIES LABELS cli TIMEOUT 900)

  # Every other command line of README.md and docs/*.md (```sh blocks, "$ " lines of plain
  # blocks) runs in a scratch directory and exits 0; the few that cannot are listed with a reason.
  add_test(NAME cli.doc_commands
           COMMAND ${Python_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_doc_commands.py
                   ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
  set_tests_properties(cli.doc_commands PROPERTIES LABELS cli TIMEOUT 1500)

  # scripts/main-job, the README's first command, run as written into a scratch directory.
  add_test(NAME cli.main_job
           COMMAND ${Python_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_main_job.py
                   ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
  set_tests_properties(cli.main_job PROPERTIES LABELS cli TIMEOUT 600)

  # install -> find_package from a fresh project -> run (needs swash for the cross-check).
  add_test(NAME install.consumer
           COMMAND ${CMAKE_COMMAND}
                   -DBUILD_DIR=${PROJECT_BINARY_DIR}
                   -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                   -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install-test
                   -DLIBDIR=${CMAKE_INSTALL_LIBDIR}
                   -DBINDIR=${CMAKE_INSTALL_BINDIR}
                   -DCXX=${CMAKE_CXX_COMPILER}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/install_consumer.cmake)
  set_tests_properties(install.consumer PROPERTIES LABELS install TIMEOUT 600)
endif()

if(TARGET swash)
  # stack-fit, setup and correction: reports, the stacks' syntax parsed back,
  # --out, --table, bad input (docs/flight_stacks.md, docs/cli.md).
  add_test(NAME cli.stack
           COMMAND ${Python_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_stack_cli.py $<TARGET_FILE:swash>)
  set_tests_properties(cli.stack PROPERTIES LABELS cli TIMEOUT 300)

  # The C header of `swash correction` compiled with the C compiler and
  # checked against `swash ik` at random points off the proof grid.
  add_test(NAME cli.correction_header
           COMMAND ${Python_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_correction_header.py $<TARGET_FILE:swash>
                   ${CMAKE_C_COMPILER})
  set_tests_properties(cli.correction_header PROPERTIES LABELS cli TIMEOUT 300)
endif()
