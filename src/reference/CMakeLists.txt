# swashplate_reference: the mechanism rebuilt in Simbody from the parameters
# alone (docs/reference_simbody.md), for tests and comparisons. It reads only
# the plain parameter struct (core/params.hpp), never our kinematics, so none
# of our formulas can leak into the reference. Not installed.
# Simbody 3.7's index types make operator== ambiguous under C++20's reversed
# candidates, so this one target is compiled as C++17.
add_library(swashplate_reference simbody_model.cpp)
target_include_directories(swashplate_reference PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>)
target_link_libraries(swashplate_reference PUBLIC Eigen3::Eigen)
target_include_directories(swashplate_reference SYSTEM PRIVATE ${Simbody_INCLUDE_DIR})
target_link_libraries(swashplate_reference PRIVATE ${Simbody_LIBRARIES})
set_target_properties(swashplate_reference PROPERTIES CXX_STANDARD 17)
target_compile_options(swashplate_reference PRIVATE -Wall -Wextra)
# Debian's Simbody is built without NDEBUG and its headers change with it
# (a State copy crashes when mixed): compile what includes them with -UNDEBUG.
set_source_files_properties(simbody_model.cpp PROPERTIES COMPILE_OPTIONS -UNDEBUG)
message(STATUS "swashplate: Simbody ${Simbody_VERSION} reference model enabled")
