# The one `stripeslam` binary. Each file in commands/ is one subcommand that
# registers itself (command_registry.h); the apps wire libraries together and
# own no algorithms.
file(GLOB STRIPESLAM_COMMAND_SOURCES CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/commands/*.cc)
list(SORT STRIPESLAM_COMMAND_SOURCES)
add_executable(stripeslam main.cc command_registry.cc inspect_input.cc ${STRIPESLAM_COMMAND_SOURCES})
set(STRIPESLAM_APP_LIBS stripeslam_frontend stripeslam_backend)
foreach(lib stripeslam_calibration stripeslam_simulation)
  if(TARGET ${lib})
    list(APPEND STRIPESLAM_APP_LIBS ${lib})
  endif()
endforeach()
target_link_libraries(stripeslam PRIVATE ${STRIPESLAM_APP_LIBS} CLI11::CLI11)
set_target_properties(stripeslam PROPERTIES RUNTIME_OUTPUT_DIRECTORY
                      ${CMAKE_BINARY_DIR}/bin)
