# otl synth (examples/synth): generator, writers, command-line options, and (when the
# KITTI readers are built) reading the output back and `otl info` on it.
if(TARGET otl_synth)
  set(_synth_sources
    test_synth_trig.cpp test_synth_geometry.cpp test_synth_scene.cpp test_synth_camera.cpp
    test_synth_detector.cpp test_synth_output.cpp test_synth_domain.cpp)
  set(_synth_libs otl::synth)
  if(TARGET otl_cli)  # run_synth and its flag table (examples/otl)
    list(APPEND _synth_sources test_synth_cli.cpp)
    list(APPEND _synth_libs otl_cli)
  endif()
  if(TARGET otl_kitti)
    list(APPEND _synth_sources test_synth_kitti.cpp)
    list(APPEND _synth_libs otl::kitti)
  endif()
  otl_add_test(otl_synth_tests SOURCES ${_synth_sources} LIBS ${_synth_libs})
  target_include_directories(otl_synth_tests PRIVATE ${PROJECT_SOURCE_DIR}/examples/otl)

  # `otl synth` then `otl info` on its output (the tool summarises what synth wrote).  The
  # command is the target name, so a cross build runs it through the emulator (qemu).
  if(TARGET otl)
    set(_synth_dir "${CMAKE_CURRENT_BINARY_DIR}/otl-synth-drive")
    add_test(NAME otl_cli_synth
             COMMAND otl synth --out ${_synth_dir} --frames 3 --seed 5 --quiet)
    add_test(NAME otl_cli_synth_info COMMAND otl info ${_synth_dir})
    add_test(NAME otl_cli_synth_bad_option COMMAND otl synth --out ${_synth_dir} --frames zero)
    set_tests_properties(otl_cli_synth PROPERTIES FIXTURES_SETUP otl_synth_drive
                         PASS_REGULAR_EXPRESSION "wrote 3 frames of sequence 0000")
    set_tests_properties(otl_cli_synth_info PROPERTIES FIXTURES_REQUIRED otl_synth_drive
                         PASS_REGULAR_EXPRESSION "boxes without points")
    set_tests_properties(otl_cli_synth_bad_option PROPERTIES PASS_REGULAR_EXPRESSION "--frames 'zero': expected a whole number in \\[1, 1000000\\]; see 'otl synth --help'")
  endif()

  # The bench programs are globbed in tests/bench (read after this file): link otl::synth
  # into ours once that directory exists.
  if(OTL_BUILD_BENCHMARKS)
    cmake_language(DEFER CALL target_link_libraries otl_bench_synth PRIVATE otl::synth)
  endif()
endif()
