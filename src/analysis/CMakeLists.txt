# swashplate::analysis: offline computations over the core: sweeps, the
# cyclic workspace, servo sizing, mixer comparison, scenarios, the stack fit
# and correction maps over the stacks layer (swashplate::stacks), and the one
# thread pool (include/swashplate/analysis/thread_pool.hpp). Double
# precision, std::vector allowed; failures are a Status, or an Outcome (a
# Status with its reason: include/swashplate/analysis/outcome.hpp) where
# options can make no sense. Links the core and the stacks
# (the layers' order: CMakeLists.txt).
file(GLOB SWASHPLATE_ANALYSIS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(swashplate_analysis ${SWASHPLATE_ANALYSIS_SOURCES})
add_library(swashplate::analysis ALIAS swashplate_analysis)
set_target_properties(swashplate_analysis PROPERTIES EXPORT_NAME analysis
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
target_link_libraries(swashplate_analysis PUBLIC swashplate_core swashplate_stacks Threads::Threads)
# Ceres for calibration's least squares (calibration.cpp) and its dual numbers
# (ceres/jet.h) for the exact derivatives of tolerance.cpp; private to the layer.
target_link_libraries(swashplate_analysis PRIVATE Ceres::ceres)
target_compile_options(swashplate_analysis PRIVATE ${SWASHPLATE_WARNINGS})
