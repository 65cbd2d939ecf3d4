# libFuzzer targets, one per parser and loader (OTL_FUZZ=ON, clang only; every object is
# already built with -fsanitize=fuzzer-no-link and, in the fuzz preset, address,undefined).
#
# ctest runs each target for 10 s from its seed corpus (tests/fuzz/corpus/<corpus>/).
# The 10-minute runs of docs/fuzzing.md, one target after the other:
#   tests/fuzz/run_all.sh 600            (build/fuzz/bin/otl_fuzz_*, scratch corpora in build/fuzz/corpora)
# A crash leaves crash-<sha1> in the working directory: rerun it with
# `build/fuzz/bin/otl_fuzz_<target> crash-<sha1>`, fix, add a Catch2 test and copy the
# input into the target's seed corpus.
if(NOT TARGET otl::kitti)
  message(WARNING "OTL_FUZZ needs the KITTI I/O library (OTL_BUILD_EXAMPLES=ON); no fuzz targets")
  return()
endif()

# otl_add_fuzzer(NAME SOURCE CORPUS [MAX_LEN n] [LIBS ...] [SOURCES ...])
function(otl_add_fuzzer name source corpus)
  cmake_parse_arguments(ARG "" "MAX_LEN" "LIBS;SOURCES" ${ARGN})
  if(NOT ARG_MAX_LEN)
    set(ARG_MAX_LEN 4096)
  endif()
  add_executable(${name} ${source} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE otl::kitti ${ARG_LIBS})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  otl_apply_flags(${name})
  # libFuzzer writes new inputs into the FIRST corpus dir: a scratch dir in the build tree,
  # so the seed corpus in the source tree stays as committed.
  set(scratch ${CMAKE_CURRENT_BINARY_DIR}/corpus-${corpus})
  file(MAKE_DIRECTORY ${scratch})
  add_test(NAME ${name}_smoke
           COMMAND $<TARGET_FILE:${name}> -max_total_time=10 -seed=1 -max_len=${ARG_MAX_LEN} -rss_limit_mb=2048
                   ${scratch} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${corpus})
  set_tests_properties(${name}_smoke PROPERTIES LABELS fuzz)
endfunction()

otl_add_fuzzer(otl_fuzz_velodyne fuzz_velodyne.cpp velodyne)
otl_add_fuzzer(otl_fuzz_calib fuzz_calib.cpp calib)
otl_add_fuzzer(otl_fuzz_labels fuzz_labels.cpp labels)
otl_add_fuzzer(otl_fuzz_detections fuzz_detections.cpp detections)
otl_add_fuzzer(otl_fuzz_frame_names fuzz_frame_names.cpp frame_names MAX_LEN 1024)
otl_add_fuzzer(otl_fuzz_cluster_features fuzz_cluster_features.cpp cluster_features MAX_LEN 65536
               LIBS otl::cluster otl::features)
otl_add_fuzzer(otl_fuzz_compact_model fuzz_compact_model.cpp compact_model MAX_LEN 65536 LIBS otl::orf)
otl_add_fuzzer(otl_fuzz_checkpoint fuzz_checkpoint.cpp checkpoint MAX_LEN 262144 LIBS otl::orf)
# The LIBSVM reader is the otl tool's; its one source file is built in (not the whole tool).
otl_add_fuzzer(otl_fuzz_libsvm fuzz_libsvm.cpp libsvm MAX_LEN 65536
               SOURCES ${PROJECT_SOURCE_DIR}/examples/otl/libsvm.cpp)
target_include_directories(otl_fuzz_libsvm PRIVATE ${PROJECT_SOURCE_DIR}/examples/otl)
if(TARGET otl::replay)
  otl_add_fuzzer(otl_fuzz_resume_state fuzz_resume_state.cpp resume_state MAX_LEN 262144 LIBS otl::replay)
else()
  message(WARNING "otl::replay not built (libstb-dev missing?): no otl_fuzz_resume_state")
endif()
