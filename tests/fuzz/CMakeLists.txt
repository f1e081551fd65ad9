# libFuzzer targets for every input parser (preset `fuzz`, clang only).
# They link only stripeslam_frontend (and the few backend sources of the
# saved-result reader) so the clang build stays small. Run with scripts/fuzz.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "STRIPESLAM_FUZZ needs clang++ (cmake --preset fuzz)")
endif()
set(STRIPESLAM_FUZZERS csv_fuzzer run_yaml_fuzzer carmen_fuzzer
    pose_graph_fuzzer)
foreach(fuzzer ${STRIPESLAM_FUZZERS})
  add_executable(${fuzzer} ${fuzzer}.cc)
  target_link_libraries(${fuzzer} PRIVATE stripeslam_frontend)
endforeach()
add_executable(saved_result_fuzzer saved_result_fuzzer.cc
  ${PROJECT_SOURCE_DIR}/backend/output/saved_result.cc
  ${PROJECT_SOURCE_DIR}/backend/output/trajectory_files.cc
  ${PROJECT_SOURCE_DIR}/backend/output/text_format.cc)
target_link_libraries(saved_result_fuzzer PRIVATE stripeslam_frontend)
list(APPEND STRIPESLAM_FUZZERS saved_result_fuzzer)
add_executable(map_fuzzer map_fuzzer.cc
  ${PROJECT_SOURCE_DIR}/backend/map/map_reader.cc)
target_link_libraries(map_fuzzer PRIVATE stripeslam_frontend)
list(APPEND STRIPESLAM_FUZZERS map_fuzzer)
foreach(fuzzer ${STRIPESLAM_FUZZERS})
  target_link_options(${fuzzer} PRIVATE -fsanitize=fuzzer)
  set_target_properties(${fuzzer} PROPERTIES RUNTIME_OUTPUT_DIRECTORY
                        ${CMAKE_BINARY_DIR}/fuzz)
endforeach()
add_custom_target(stripeslam_fuzzers DEPENDS ${STRIPESLAM_FUZZERS})
