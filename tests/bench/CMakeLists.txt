# One program per hot path: tests/bench/bench_<name>.cpp -> bin/otl_bench_<name>.
# ctest runs each once with --smoke so they keep building and running; the numbers in
# docs/benchmarks.md come from runs by hand (the command is given there).
file(GLOB OTL_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(source ${OTL_BENCH_SOURCES})
  get_filename_component(stem ${source} NAME_WE)
  string(REGEX REPLACE "^bench_" "" name ${stem})
  set(target otl_bench_${name})
  # The pipeline bench opens the drive the way `otl replay` does.
  if(name STREQUAL "pipeline" AND NOT TARGET otl_replay)
    continue()
  endif()
  add_executable(${target} ${source})
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${target} PRIVATE OTL_DEFAULT_DATA_DIR="${OTL_DEFAULT_DATA_DIR}")
  # Benches may read the real KITTI frames, so they get the host KITTI readers too.
  set(libs otl::otl otl::port_posix)
  if(TARGET otl_kitti)
    list(APPEND libs otl::kitti)
  endif()
  if(TARGET otl_replay)
    list(APPEND libs otl::replay)
  endif()
  target_link_libraries(${target} PRIVATE ${libs})
  otl_apply_flags(${target})
  add_test(NAME ${target}_smoke COMMAND ${target} --smoke)
  set_tests_properties(${target}_smoke PROPERTIES TIMEOUT 300)
endforeach()

# tests/bench/arm_relative.sh's comparison step on fixed outputs (the qemu runs themselves take
# minutes and stay out of ctest): every row's ARM/x86 ratio, their mean, a differing digest.
find_program(OTL_BENCH_PYTHON3 python3)
if(OTL_BENCH_PYTHON3 AND NOT CMAKE_CROSSCOMPILING)
  add_test(NAME otl_bench_arm_compare
    COMMAND ${OTL_BENCH_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/tools/arm_compare.py demo
            ${CMAKE_CURRENT_SOURCE_DIR}/tools/testdata aarch64)
  set_tests_properties(otl_bench_arm_compare PROPERTIES PASS_REGULAR_EXPRESSION
    "geometric mean of 3 row ratios x4[.]00[^\n]*CPU 8[.]0 s / 2[.]0 s = x4[.]00[^\n]*DIFFERENT from x86")
endif()
