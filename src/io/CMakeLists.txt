# swashplate::io: the text formats the edges share: parameter files (TOML) and
# their schema, command histories (over analysis' CommandHistory), MJCF,
# numbers as text both ways and the one-line description of a failed Status.
# Above analysis in the layers' order (CMakeLists.txt): it links core and
# analysis. Not real-time: strings, the heap and exceptions are allowed here.
file(GLOB SWASHPLATE_IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(swashplate_io ${SWASHPLATE_IO_SOURCES})
add_library(swashplate::io ALIAS swashplate_io)
set_target_properties(swashplate_io PROPERTIES EXPORT_NAME io
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
target_link_libraries(swashplate_io PUBLIC swashplate_core swashplate_analysis PRIVATE $<BUILD_INTERFACE:swashplate_toml>)
target_compile_options(swashplate_io PRIVATE ${SWASHPLATE_WARNINGS})
