# `otl replay` (examples/replay, examples/otl/cmd_replay.cpp) end to end on a small synthetic
# drive: outputs and metrics, --ablation, --frames, kill and resume, bad inputs.  The commands
# run in-process through the otl_cli library (the kill-and-resume case forks a child), so a
# cross build runs everything under qemu.
if(TARGET otl_cli AND TARGET otl::replay)
  otl_add_test(otl_replay_tests
    SOURCES test_replay_end_to_end.cpp test_replay_resume.cpp test_replay_inputs.cpp test_replay_teachers.cpp test_replay_outputs.cpp
            test_replay_synth.cpp test_replay_scorer.cpp
            test_outputs_faults.cpp
    LIBS otl_cli)
  set(_replay_drive "${CMAKE_CURRENT_BINARY_DIR}/otl-replay-drive")
  target_compile_definitions(otl_replay_tests PRIVATE OTL_REPLAY_DRIVE_DIR="${_replay_drive}")

  # The drive is written once per ctest run (a hidden test case), then read by every case.
  add_test(NAME otl_replay_drive COMMAND otl_replay_tests "replay fixture: write the synthetic drive")
  set_tests_properties(otl_replay_drive PROPERTIES FIXTURES_SETUP otl_replay_drive)
  set(_replay_fixture_file "${CMAKE_CURRENT_BINARY_DIR}/otl_replay_tests_fixture.cmake")
  file(WRITE "${_replay_fixture_file}"
    "if(otl_replay_tests_TESTS)\n"
    "  set_tests_properties(\${otl_replay_tests_TESTS} PROPERTIES FIXTURES_REQUIRED otl_replay_drive)\n"
    "endif()\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES "${_replay_fixture_file}")
endif()

# A 10-frame replay of the real data through the otl binary (the asan preset runs it under
# ASan + UBSan): skipped when the data is absent.
if(TARGET otl)
  add_test(NAME otl_replay_real_data_short
           COMMAND ${CMAKE_COMMAND} -DOTL=$<TARGET_FILE:otl> -DDATA_DIR=${OTL_DEFAULT_DATA_DIR}
                   -DOUT=${CMAKE_CURRENT_BINARY_DIR}/otl-replay-real-short -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/run_replay_on_data.cmake)
  set_tests_properties(otl_replay_real_data_short PROPERTIES SKIP_REGULAR_EXPRESSION "real KITTI data absent: skipped"
                       TIMEOUT 600)
endif()
