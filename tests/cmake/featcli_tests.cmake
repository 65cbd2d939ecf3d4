# `otl features` (examples/otl/cmd_features.cpp) and the step it shares with `otl cluster`
# (examples/otl/cluster_frame.cpp).  The Catch2 binary runs both commands in-process through
# the otl_cli library; the ctests run the otl target, so cross builds go through qemu.
if(TARGET otl_cli)
  otl_add_test(otl_featcli_tests SOURCES test_featcli.cpp LIBS otl_cli)

  set(_featcli_sample ${CMAKE_BINARY_DIR}/examples/otl/otl-sample/velodyne/0000/000000.bin)
  set(_featcli_out ${CMAKE_CURRENT_BINARY_DIR}/otl-featcli)
  file(MAKE_DIRECTORY ${_featcli_out})
  add_test(NAME otl_featcli_cli_help COMMAND otl features --help)
  set_tests_properties(otl_featcli_cli_help PROPERTIES PASS_REGULAR_EXPRESSION "usage: otl features FRAME.bin")
  # Exit codes 2 (usage) and 1 (unreadable frame) are checked exactly in otl_featcli_tests.
  add_test(NAME otl_featcli_cli_bad_flag COMMAND otl features --bogus x.bin)
  add_test(NAME otl_featcli_cli_bad_convention COMMAND otl features --convention pca x.bin)
  add_test(NAME otl_featcli_cli_missing_file COMMAND otl features /nonexistent/000000.bin)
  set_tests_properties(otl_featcli_cli_bad_flag otl_featcli_cli_bad_convention otl_featcli_cli_missing_file
                       PROPERTIES WILL_FAIL TRUE)
  add_test(NAME otl_featcli_cli_sample_csv
           COMMAND otl features ${_featcli_sample} --z-min -10 --csv ${_featcli_out}/sample.csv)
  add_test(NAME otl_featcli_cli_sample_libsvm
           COMMAND otl features ${_featcli_sample} --z-min -10 --convention reference
                   --libsvm ${_featcli_out}/sample.libsvm)
  set_tests_properties(otl_featcli_cli_sample_csv PROPERTIES FIXTURES_REQUIRED otl_sample
                       PASS_REGULAR_EXPRESSION "wrote [1-9][0-9]* CSV rows.*RESULT clusters=[1-9][0-9]* described=[1-9]")
  set_tests_properties(otl_featcli_cli_sample_libsvm PROPERTIES FIXTURES_REQUIRED otl_sample
                       PASS_REGULAR_EXPRESSION "wrote [1-9][0-9]* LIBSVM rows.*RESULT clusters=[1-9][0-9]* described=[1-9]")
endif()
