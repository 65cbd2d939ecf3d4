# Fails when a bare-metal ELF links a heap allocator, operator new or exception throwing.
#
#   cmake -DNM=<arm-none-eabi-nm> -DELF=<image> [-DMAP=<linker map with --cref>] -P check_no_heap.cmake
#
# Why the final ELF and not the sources: EIGEN_NO_MALLOC is only an eigen_assert (nothing
# under NDEBUG), and code that is never executed still links malloc (Eigen's LDLT on fixed
# matrices does).  What the linker kept is the only proof.  With MAP, each offending symbol
# is reported with the objects that reference it, taken from the map's cross-reference table.
#
# Forbidden (mangled names, anchored regexes):
#   the C allocator entry points (newlib/picolibc spell some of them _x_r) and sbrk;
#   every operator new form: _Znw / _Zna + size_t (j on 32-bit, m on 64-bit) + any suffix;
#   __cxa_allocate_exception and __cxa_throw (a throw allocates its exception object).
# free/operator delete are not forbidden: without an allocator they can release nothing,
# and a virtual destructor's deleting variant references operator delete even in code
# that never calls new.
cmake_minimum_required(VERSION 3.25)

foreach(required NM ELF)
  if(NOT DEFINED ${required})
    message(FATAL_ERROR "check_no_heap: pass -D${required}=...")
  endif()
endforeach()

set(forbidden_symbol_patterns
  "^(_)?malloc(_r)?$" "^(_)?calloc(_r)?$" "^(_)?realloc(_r)?$" "^reallocarray$"
  "^(_)?memalign(_r)?$" "^aligned_alloc$" "^posix_memalign$" "^p?valloc$" "^_?sbrk(_r)?$"
  "^_Zn[wa][jm]"
  "^__cxa_allocate_exception$" "^__cxa_throw$")

execute_process(COMMAND "${NM}" "${ELF}" OUTPUT_VARIABLE nm_output ERROR_VARIABLE nm_error RESULT_VARIABLE nm_result)
if(NOT nm_result EQUAL 0)
  message(FATAL_ERROR "check_no_heap: '${NM} ${ELF}' failed (${nm_result}): ${nm_error}")
endif()

# nm lines: "<address> <type> <name>" for symbols in the image, "<type> <name>" without an
# address for undefined ones.  Weak undefined symbols (w, v) are references that nothing
# satisfied, so no code came with them: they do not count.
string(REPLACE "\n" ";" nm_lines "${nm_output}")
set(linked_symbol_count 0)
set(offending_symbols "")
foreach(line IN LISTS nm_lines)
  if(NOT line MATCHES "^[0-9a-fA-F]+ ([A-Za-z]) (.+)$")
    continue()
  endif()
  set(symbol_name "${CMAKE_MATCH_2}")
  math(EXPR linked_symbol_count "${linked_symbol_count} + 1")
  foreach(pattern IN LISTS forbidden_symbol_patterns)
    if(symbol_name MATCHES "${pattern}")
      list(APPEND offending_symbols "${symbol_name}")
      break()
    endif()
  endforeach()
endforeach()

if(linked_symbol_count EQUAL 0)
  message(FATAL_ERROR "check_no_heap: ${ELF}: nm listed no symbols (stripped image?), nothing was checked")
endif()

if(NOT offending_symbols)
  message(STATUS "check_no_heap: ${ELF}: ok, none of malloc/new/throw among ${linked_symbol_count} linked symbols")
  return()
endif()

# Who pulled each symbol in: the map's cross-reference table lists a symbol at column 0
# with its defining file, followed by indented lines naming every file that references it.
if(DEFINED MAP AND EXISTS "${MAP}")
  file(STRINGS "${MAP}" map_lines)
  set(in_cross_reference_table FALSE)
  set(current_symbol "")
  foreach(line IN LISTS map_lines)
    if(line MATCHES "^Cross Reference Table")
      set(in_cross_reference_table TRUE)
    elseif(NOT in_cross_reference_table)
      continue()
    elseif(line MATCHES "^([^ ]+) +(.+)$")
      set(current_symbol "${CMAKE_MATCH_1}")
      set(origin_of_${current_symbol} " defined in ${CMAKE_MATCH_2}")
    elseif(line MATCHES "^ +(.+)$" AND current_symbol IN_LIST offending_symbols)
      string(APPEND origin_of_${current_symbol} "\n      referenced from ${CMAKE_MATCH_1}")
    endif()
  endforeach()
endif()

# One indented line per symbol, "forbidden symbol <name>:", so message() keeps the layout
# and the canary tests can match a symbol exactly.
set(report "")
foreach(symbol IN LISTS offending_symbols)
  if(NOT DEFINED origin_of_${symbol})
    set(origin_of_${symbol} " (pass -DMAP=<map linked with --cref> to see who references it)")
  endif()
  string(APPEND report "\n  forbidden symbol ${symbol}:${origin_of_${symbol}}")
endforeach()
message(FATAL_ERROR "check_no_heap: ${ELF} links heap allocation or exception throwing:${report}")
