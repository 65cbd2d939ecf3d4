# libFuzzer targets for the KITTI parsers (OTL_FUZZ=ON, clang only; every object is already
# built with -fsanitize=fuzzer-no-link and, in the fuzz preset, address,undefined).
#
# ctest runs each target for 10 s from its seed corpus (tests/fuzz/corpus/<target>/).
# A long run by hand, keeping what it finds in a scratch corpus:
#   mkdir -p /tmp/corpus-calib && build/h-fuzz/bin/otl_fuzz_calib -max_total_time=3600 \
#       -max_len=4096 -jobs=2 /tmp/corpus-calib tests/fuzz/corpus/calib
# (same for otl_fuzz_velodyne with tests/fuzz/corpus/velodyne; a crash leaves crash-<sha1>
# in the working directory: rerun it with `build/h-fuzz/bin/otl_fuzz_calib crash-<sha1>`).
if(NOT TARGET otl::kitti)
  message(WARNING "OTL_FUZZ needs the KITTI I/O library (OTL_BUILD_EXAMPLES=ON); no fuzz targets")
  return()
endif()

function(otl_add_fuzzer name source corpus)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE otl::kitti)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  otl_apply_flags(${name})
  # libFuzzer writes new inputs into the FIRST corpus dir: a scratch dir in the build tree,
  # so the seed corpus in the source tree stays as committed.
  set(scratch ${CMAKE_CURRENT_BINARY_DIR}/corpus-${corpus})
  file(MAKE_DIRECTORY ${scratch})
  add_test(NAME ${name}_smoke
           COMMAND $<TARGET_FILE:${name}> -max_total_time=10 -seed=1 -max_len=4096
                   ${scratch} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${corpus})
endfunction()

otl_add_fuzzer(otl_fuzz_velodyne fuzz_velodyne.cpp velodyne)
otl_add_fuzzer(otl_fuzz_calib fuzz_calib.cpp calib)
