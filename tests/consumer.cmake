# ctest driver for tests/consumer: install this build into a scratch prefix, configure the
# consumer against it (same compiler / toolchain), build it and run it (through the
# cross emulator when there is one).
#   -DBUILD_DIR= -DSOURCE_DIR= -DTOOLCHAIN= -DEMULATOR= (a ;-list) -DCXX=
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
    -Dotl_DIR=${prefix}/lib/cmake/otl -DCMAKE_CXX_COMPILER=${CXX})
if(TOOLCHAIN)
  # Cross: the toolchain re-roots CMAKE_PREFIX_PATH, so otl_DIR names the package directly.
  list(APPEND args -DCMAKE_TOOLCHAIN_FILE=${TOOLCHAIN})
endif()
run(${CMAKE_COMMAND} ${args})
run(${CMAKE_COMMAND} --build ${work})
find_program(exe otl_consumer PATHS ${work} NO_DEFAULT_PATH REQUIRED)
run(${EMULATOR} ${exe})
