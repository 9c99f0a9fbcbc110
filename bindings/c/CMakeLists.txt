# swashplate::c: the C API for firmware (swashplate.h), a static library over
# the float core. Installed with the package (header and library, target
# swashplate::c). Its host test is tests/c.
add_library(swashplate_c STATIC swashplate_c.cpp)
add_library(swashplate::c ALIAS swashplate_c)
set_target_properties(swashplate_c PROPERTIES EXPORT_NAME c)
target_include_directories(swashplate_c PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(swashplate_c PUBLIC swashplate_core)
target_compile_options(swashplate_c PRIVATE ${SWASHPLATE_WARNINGS})
install(TARGETS swashplate_c EXPORT swashplateTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(FILES swashplate.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
