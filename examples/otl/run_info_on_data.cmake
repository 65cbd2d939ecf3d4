# cmake -DOTL=<otl> [-DEMULATOR=<runner>] -DDATA_DIR=<dir> -P run_info_on_data.cmake
# Runs `otl info` on the real KITTI sample ($OTL_DATA_DIR overrides DATA_DIR); prints the
# skip marker when the data is absent, fails when otl fails.
if(DEFINED ENV{OTL_DATA_DIR})
  set(DATA_DIR "$ENV{OTL_DATA_DIR}")
endif()
if(NOT IS_DIRECTORY "${DATA_DIR}")
  message("otl info: real KITTI data absent: skipped (${DATA_DIR})")
  return()
endif()
execute_process(COMMAND ${EMULATOR} ${OTL} info ${DATA_DIR} RESULT_VARIABLE result)
if(NOT result EQUAL 0)
  message(FATAL_ERROR "otl info ${DATA_DIR} failed: ${result}")
endif()
