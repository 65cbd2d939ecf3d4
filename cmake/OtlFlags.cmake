# Compile flags shared by every otl target.
#
# otl_apply_flags(<target> [LIB])
#   Strict warnings on every target (C and C++ sources); LIB targets (lib/) also build without exceptions
#   and RTTI, so the library stays freestanding-clean.  -ffp-contract=off keeps float
#   results bit-identical across x86 and ARM: GCC would otherwise fuse a*b+c into an
#   FMA on aarch64 but not on x86-64, and replays would diverge.

set(OTL_WARNINGS
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wsign-conversion
  -Wdouble-promotion -Wcast-qual -Wundef $<$<COMPILE_LANGUAGE:CXX>:-Wold-style-cast>)

# float-cast-overflow (a float -> int cast out of range, e.g. (int)1e20) is not part of
# -fsanitize=undefined in GCC (it is in clang): named explicitly, and not recoverable either.
set(OTL_SANITIZER_FLAGS -fsanitize=address,undefined,float-cast-overflow -fno-omit-frame-pointer
    -fno-sanitize-recover=undefined,float-cast-overflow)

function(otl_apply_flags target)
  cmake_parse_arguments(ARG "LIB" "" "" ${ARGN})
  target_compile_options(${target} PRIVATE ${OTL_WARNINGS} -ffp-contract=off)
  if(OTL_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
  if(ARG_LIB)
    target_compile_options(${target} PRIVATE "$<$<COMPILE_LANGUAGE:CXX>:-fno-exceptions;-fno-rtti>")
  endif()
  if(OTL_BAREMETAL)
    target_compile_options(${target} PRIVATE -ffunction-sections -fdata-sections)
  endif()
endfunction()

if(OTL_SANITIZE)
  add_compile_options(${OTL_SANITIZER_FLAGS})
  add_link_options(-fsanitize=address,undefined,float-cast-overflow)
endif()

# The check level changes inline code in public headers, so it is global (one value per
# build, never per target: that would break the ODR).
add_compile_definitions(OTL_CHECK_LEVEL=${OTL_CHECK_LEVEL})

# libFuzzer builds: every otl object is coverage-instrumented and sanitized; the fuzz
# executables add -fsanitize=fuzzer themselves (tests/fuzz).
if(OTL_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "OTL_FUZZ needs clang (libFuzzer); use the fuzz preset")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
