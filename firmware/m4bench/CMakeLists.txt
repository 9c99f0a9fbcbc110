# The Cortex-M4F bench program for QEMU's mps2-an386 (scripts/bench-m4,
# bench/README.md "Cortex-M4F under QEMU"). Configured by firmware/ when
# SWP_M4BENCH_DATA names the generated inputs and expected results
# (m4bench_generate, firmware/m4bench/host).
#
# Model<float>() is built from the default Params exactly as bench/ops.hpp
# builds it (in double, then cast: soft-float at start-up only, with mass
# data for the inverse dynamics). The program keeps a heap (_sbrk from
# `end`, an386.ld) for newlib's start-up; the firmware ELFs have none.
add_executable(swashplate_m4bench.elf
  m4bench.cpp startup.c semihosting.c ${SWP_M4BENCH_DATA})
target_include_directories(swashplate_m4bench.elf PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(swashplate_m4bench.elf PRIVATE swashplate_fw m)
set_target_properties(swashplate_m4bench.elf PROPERTIES LINKER_LANGUAGE CXX
  LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/an386.ld)
target_compile_options(swashplate_m4bench.elf PRIVATE -Wall -Wextra)
# Own startup (startup.c) and memory map (an386.ld) instead of newlib's crt0.
target_link_options(swashplate_m4bench.elf PRIVATE -nostartfiles
  -T${CMAKE_CURRENT_SOURCE_DIR}/an386.ld
  -Wl,-Map=${CMAKE_CURRENT_BINARY_DIR}/swashplate_m4bench.map)
