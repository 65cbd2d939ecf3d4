# cmake -DOTL=<otl> -DDATA_DIR=<dir> -DOUT=<dir> -P run_replay_on_data.cmake
# A short `otl replay` of the real KITTI sample (the first 10 sweeps of tracking 0000, found
# in its velodyne directory; $OTL_DATA_DIR
# overrides DATA_DIR) with --strict, so a sanitizer report, a crash or a warning on the real
# data fails the test; prints the skip marker when the data is absent.
if(DEFINED ENV{OTL_DATA_DIR})
  set(DATA_DIR "$ENV{OTL_DATA_DIR}")
endif()
if(NOT IS_DIRECTORY "${DATA_DIR}")
  message("otl replay: real KITTI data absent: skipped (${DATA_DIR})")
  return()
endif()
file(GLOB sweeps "${DATA_DIR}/tracking/training/velodyne/0000/*.bin")
list(SORT sweeps)
list(LENGTH sweeps count)
if(count LESS 10)
  message(FATAL_ERROR "${DATA_DIR}/tracking/training/velodyne/0000: ${count} sweeps, want >= 10")
endif()
list(GET sweeps 0 first)
get_filename_component(first "${first}" NAME_WE)
math(EXPR first "${first}")  # "000020" -> 20
math(EXPR last "${first} + 10")
execute_process(COMMAND ${OTL} replay ${DATA_DIR} --frames ${first}:${last} --out ${OUT} --force --pictures 0
                        --no-comparators --strict
                RESULT_VARIABLE result)
if(NOT result EQUAL 0)
  message(FATAL_ERROR "otl replay ${DATA_DIR} --frames ${first}:${last} failed: ${result}")
endif()
