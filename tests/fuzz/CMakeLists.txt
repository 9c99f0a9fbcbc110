# libFuzzer targets (SWASHPLATE_FUZZ=ON, clang only). The library and these
# sources are compiled with -fsanitize=fuzzer-no-link,address,undefined by
# the top-level CMakeLists.txt; the targets add libFuzzer's main here.
# Run them with scripts/fuzz. They need the core and io layers only (not
# analysis), so scripts/fuzz builds no more than that.
foreach(target fuzz_params_file fuzz_kinematics fuzz_dynamics fuzz_parse)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE swashplate::core swashplate::io)
  target_compile_options(${target} PRIVATE -Wall -Wextra)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
