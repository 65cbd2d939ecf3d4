# Issue 19 items 1-3: one grammar for every otl command (examples/otl/args.cpp).  The test runs
# the otl binary (--help, -h, --version, a mistyped flag, a bad value: one-line errors, exit 2)
# and checks that every `otl CMD --flag` in README.md and docs/ is a flag of CMD.  Host only:
# it starts the binary through the shell.
if(TARGET otl AND TARGET otl_cli AND NOT CMAKE_CROSSCOMPILING)
  otl_add_test(otl_cli_grammar_tests SOURCES test_cli_grammar.cpp LIBS otl_cli)
  target_compile_definitions(otl_cli_grammar_tests PRIVATE OTL_CLI_BINARY="$<TARGET_FILE:otl>"
                                                           OTL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(otl_cli_grammar_tests otl)
endif()
