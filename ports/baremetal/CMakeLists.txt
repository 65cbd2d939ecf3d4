# Cortex-M7 self-test image (reached only for CMAKE_SYSTEM_NAME Generic: the
# arm-none-eabi toolchain, where tests/ and examples/ are off and enable_testing() is on).
#
#   otl_m7_selftest      runs every module's self-test and reads the golden model files
#                        (tests/data/golden, embedded) under qemu-system-arm (ctest)
#   check_no_heap.cmake  fails the build when the image links malloc, new or throw
#   otl_m7_heap_canary   links malloc + new on purpose; ctest proves the check sees them

set(OTL_M7_CHECK_NO_HEAP "${CMAKE_CURRENT_SOURCE_DIR}/check_no_heap.cmake")
# The size tool sits next to nm with the same target prefix (arm-none-eabi-size).
string(REGEX REPLACE "nm$" "size" OTL_M7_SIZE_TOOL "${CMAKE_NM}")

# otl_m7_image(<target> SOURCES ... [LIBS ...]): one bare-metal ELF, built freestanding-clean
# (-fno-exceptions -fno-rtti), with a linker map carrying the cross-reference table that
# check_no_heap.cmake uses to name who pulled a forbidden symbol in.
function(otl_m7_image target)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${target} ${ARG_SOURCES})
  target_link_libraries(${target} PRIVATE ${ARG_LIBS})
  otl_apply_flags(${target} LIB)
  # --no-demangle: the map must spell symbols the way nm prints them.
  target_link_options(${target} PRIVATE "LINKER:-Map=$<TARGET_FILE:${target}>.map,--cref,--no-demangle")
  # picolibc's integer-only printf (the specs map vfprintf to __i_vfprintf): the images
  # print integers and strings only, and the double variant costs about 6 KiB of flash.
  target_link_options(${target} PRIVATE -DPICOLIBC_INTEGER_PRINTF_SCANF)
endfunction()

# The nm check as a command line; the same one runs after the link and as a ctest.
function(otl_m7_check_no_heap_command out_var target)
  set(${out_var} "${CMAKE_COMMAND}" "-DNM=${CMAKE_NM}" "-DELF=$<TARGET_FILE:${target}>"
      "-DMAP=$<TARGET_FILE:${target}>.map" -P "${OTL_M7_CHECK_NO_HEAP}" PARENT_SCOPE)
endfunction()

# The golden model files (tests/data/golden) embedded as const arrays (embed_golden.cmake,
# at configure time) and read by the "golden" self-test (golden_check.cpp), through the C++
# readers and through otl.h: the image has no file system.
include(embed_golden.cmake)
otl_m7_embed_golden(_otl_golden_source "${PROJECT_SOURCE_DIR}/tests/data/golden")
otl_m7_image(otl_m7_selftest SOURCES selftest_main.cpp golden_check.cpp "${_otl_golden_source}"
  LIBS otl::otl otl::capi)
target_include_directories(otl_m7_selftest PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests/data/golden)
otl_m7_check_no_heap_command(_otl_selftest_check otl_m7_selftest)
add_custom_command(TARGET otl_m7_selftest POST_BUILD
  COMMAND ${_otl_selftest_check}
  COMMAND "${OTL_M7_SIZE_TOOL}" "$<TARGET_FILE:otl_m7_selftest>"
  COMMENT "otl_m7_selftest: no-heap check and image size"
  VERBATIM)

# CMAKE_CROSSCOMPILING_EMULATOR (toolchain) ends in -kernel: ctest runs qemu-system-arm on the ELF.
add_test(NAME otl_m7_selftest COMMAND otl_m7_selftest)
# The exit code decides; the regex also catches a FAIL line should the exit status get lost.
set_tests_properties(otl_m7_selftest PROPERTIES TIMEOUT 60 FAIL_REGULAR_EXPRESSION "RESULT: FAIL")
add_test(NAME otl_m7_selftest_no_heap COMMAND ${_otl_selftest_check})

# Negative control: built with everything else, but without the post-build check (it
# must link malloc and new); one ctest per symbol requires the check to name it.
otl_m7_image(otl_m7_heap_canary SOURCES heap_canary_main.cpp)
otl_m7_check_no_heap_command(_otl_canary_check otl_m7_heap_canary)
foreach(expected_symbol malloc _Znwj)
  add_test(NAME otl_m7_heap_canary_detects_${expected_symbol} COMMAND ${_otl_canary_check})
  set_tests_properties(otl_m7_heap_canary_detects_${expected_symbol} PROPERTIES
    PASS_REGULAR_EXPRESSION "forbidden symbol ${expected_symbol}:")
endforeach()

# The C API tests (tests/capi/test_capi.c, C99) in an image of their own: the C API's step,
# read-out, save / load and prediction, and its bad-input checks, on the M7.  The no-heap
# check proves the allocation-free property here (the host tests count heap calls).
otl_m7_image(otl_m7_capi_tests
  SOURCES ${PROJECT_SOURCE_DIR}/tests/capi/test_capi.c ${PROJECT_SOURCE_DIR}/examples/c_ecu_loop/ecu_scene.c
  LIBS otl::capi)
target_include_directories(otl_m7_capi_tests PRIVATE
  ${PROJECT_SOURCE_DIR}/tests/capi ${PROJECT_SOURCE_DIR}/examples/c_ecu_loop)
otl_m7_check_no_heap_command(_otl_capi_check otl_m7_capi_tests)
add_custom_command(TARGET otl_m7_capi_tests POST_BUILD
  COMMAND ${_otl_capi_check}
  COMMAND "${OTL_M7_SIZE_TOOL}" "$<TARGET_FILE:otl_m7_capi_tests>"
  COMMENT "otl_m7_capi_tests: no-heap check and image size"
  VERBATIM)
add_test(NAME otl_m7_capi_tests COMMAND otl_m7_capi_tests)
set_tests_properties(otl_m7_capi_tests PROPERTIES TIMEOUT 300 FAIL_REGULAR_EXPRESSION "RESULT: FAIL")
add_test(NAME otl_m7_capi_tests_no_heap COMMAND ${_otl_capi_check})
