# swashplate::stacks: the flight stacks (ArduPilot, PX4, Rotorflight), one
# header and one source each: the stack's mixing law, its one parameter
# table, its text syntax and its setup procedure (docs/flight_stacks.md).
# Double precision; the laws allocate nothing; settings and text are edges
# (strings, std::invalid_argument). Links the core only.
file(GLOB SWASHPLATE_STACKS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(swashplate_stacks ${SWASHPLATE_STACKS_SOURCES})
add_library(swashplate::stacks ALIAS swashplate_stacks)
set_target_properties(swashplate_stacks PROPERTIES EXPORT_NAME stacks
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
target_link_libraries(swashplate_stacks PUBLIC swashplate_core)
target_compile_options(swashplate_stacks PRIVATE ${SWASHPLATE_WARNINGS})
