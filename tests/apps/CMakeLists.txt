# Command-line tests: they run the built `stripeslam` binary
# (STRIPESLAM_BINARY) on good and broken inputs.
stripeslam_add_test(NAME cli_test
  SRCS cli_runner.cc help_test.cc config_command_test.cc bad_input_test.cc
       determinism_test.cc stale_outputs_test.cc ../support/sample_run.cc
  LINK_LIBS stripeslam_frontend)
add_dependencies(cli_test stripeslam)
