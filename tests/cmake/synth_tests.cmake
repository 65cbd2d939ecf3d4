# otl synth (examples/synth): generator, writers, command-line options.
if(TARGET otl_synth)
  set(_synth_libs otl::synth)
  if(TARGET otl_kitti)
    list(APPEND _synth_libs otl::kitti)
  endif()
  otl_add_test(otl_synth_tests
    SOURCES
      test_synth_trig.cpp test_synth_geometry.cpp test_synth_scene.cpp test_synth_camera.cpp
      test_synth_detector.cpp test_synth_output.cpp test_synth_cli.cpp
      ${PROJECT_SOURCE_DIR}/examples/otl/cmd_synth.cpp
    LIBS ${_synth_libs})
  if(TARGET otl_kitti)
    target_compile_definitions(otl_synth_tests PRIVATE OTL_SYNTH_HAVE_KITTI=1)
  endif()
  # The bench programs are globbed in tests/bench (processed after this file): link
  # otl::synth into ours once that directory has been read.
  cmake_language(DEFER CALL target_link_libraries otl_bench_synth PRIVATE otl::synth)
endif()
