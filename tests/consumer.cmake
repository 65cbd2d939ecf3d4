# ctest driver for tests/consumer: install this build into a scratch prefix, configure the
# consumer against it (same compiler / toolchain), build it and run it (through the
# cross emulator when there is one).
#   -DBUILD_DIR= -DSOURCE_DIR= -DTOOLCHAIN= -DEMULATOR= (a ;-list) -DCXX= -DCC=
cmake_minimum_required(VERSION 3.25)
set(prefix ${BUILD_DIR}/consumer/prefix)
set(work ${BUILD_DIR}/consumer/build)
file(REMOVE_RECURSE ${BUILD_DIR}/consumer)

function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    string(REPLACE ";" " " cmd "${ARGN}")
    message(FATAL_ERROR "consumer test: '${cmd}' failed (${rc})")
  endif()
endfunction()

run(${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})
set(args -S ${SOURCE_DIR}/tests/consumer -B ${work} -G Ninja -DCMAKE_BUILD_TYPE=Release
    -Dotl_DIR=${prefix}/lib/cmake/otl -DCMAKE_CXX_COMPILER=${CXX} -DCMAKE_C_COMPILER=${CC}
    -DOTL_C_EXAMPLE_DIR=${SOURCE_DIR}/examples/c_ecu_loop)
if(TOOLCHAIN)
  # Cross: the toolchain re-roots CMAKE_PREFIX_PATH, so otl_DIR names the package directly.
  list(APPEND args -DCMAKE_TOOLCHAIN_FILE=${TOOLCHAIN})
endif()
run(${CMAKE_COMMAND} ${args})
run(${CMAKE_COMMAND} --build ${work})
find_program(exe otl_consumer PATHS ${work} NO_DEFAULT_PATH REQUIRED)
run(${EMULATOR} ${exe})
# The C example against the installed otl.h / otl::capi: learns and saves its model.
find_program(c_exe otl_consumer_c_ecu_loop PATHS ${work} NO_DEFAULT_PATH REQUIRED)
run(${EMULATOR} ${c_exe} ${work}/c_ecu_loop_model.bin)
if(NOT EXISTS ${work}/c_ecu_loop_model.bin)
  message(FATAL_ERROR "consumer test: the C example wrote no model")
endif()
