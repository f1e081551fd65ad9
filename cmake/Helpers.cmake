# stripeslam_add_test(NAME name SRCS a.cc b.cc LINK_LIBS lib...)
# builds one GoogleTest binary and registers its tests with CTest. Tests run
# with the repository root as working directory so data/ paths resolve.
include(GoogleTest)
function(stripeslam_add_test)
  cmake_parse_arguments(ARG "" "NAME" "SRCS;LINK_LIBS" ${ARGN})
  add_executable(${ARG_NAME} ${ARG_SRCS})
  target_link_libraries(${ARG_NAME} PRIVATE ${ARG_LINK_LIBS} GTest::gtest
                        GTest::gtest_main)
  gtest_discover_tests(${ARG_NAME}
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
    DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "STRIPESLAM_BINARY=$<TARGET_FILE:stripeslam>")
endfunction()

# stripeslam_add_benchmark(NAME name SRCS ... LINK_LIBS ...)
function(stripeslam_add_benchmark)
  cmake_parse_arguments(ARG "" "NAME" "SRCS;LINK_LIBS" ${ARGN})
  if(NOT STRIPESLAM_BUILD_BENCHMARKS)
    return()
  endif()
  add_executable(${ARG_NAME} ${ARG_SRCS})
  target_link_libraries(${ARG_NAME} PRIVATE ${ARG_LINK_LIBS}
                        benchmark::benchmark)
  set_target_properties(${ARG_NAME} PROPERTIES
    RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
endfunction()
