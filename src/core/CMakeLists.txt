# swashplate::core: the real-time core (docs/model.md). Every source of this
# folder, templated on the scalar and instantiated for double and float; no
# heap allocation, no exceptions. The firmware build (firmware/) compiles the
# same folder.
file(GLOB SWASHPLATE_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(swashplate_core ${SWASHPLATE_CORE_SOURCES})
add_library(swashplate::core ALIAS swashplate_core)
set_target_properties(swashplate_core PROPERTIES EXPORT_NAME core
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
target_include_directories(swashplate_core PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(swashplate_core PUBLIC Eigen3::Eigen)
target_compile_features(swashplate_core PUBLIC cxx_std_20)
# -fno-math-errno: the core never reads errno, so sqrt and friends inline
# without their errno fallback path. -fno-exceptions: nothing here throws or
# catches, and a throw added later fails to compile here as it would in the
# firmware's build (firmware/toolchain-cortex-m4f.cmake passes it too). Both
# are PRIVATE: they apply to the core's own sources, not to its users.
target_compile_options(swashplate_core PRIVATE ${SWASHPLATE_WARNINGS} -fno-math-errno -fno-exceptions)
if(SWASHPLATE_SANITIZE)
  target_link_options(swashplate_core INTERFACE -fsanitize=${SWASHPLATE_SANITIZE})
endif()
