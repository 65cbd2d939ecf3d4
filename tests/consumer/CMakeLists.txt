# A tiny downstream project: finds an installed otl and links otl::otl, the way an ECU
# integration would, and builds the C example (examples/c_ecu_loop, C99) against otl::capi.
# tests/consumer.cmake installs the build and drives this project.
#   -DOTL_C_EXAMPLE_DIR=<source>/examples/c_ecu_loop
cmake_minimum_required(VERSION 3.25)
project(otl_consumer LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(otl 0.3 REQUIRED)

add_executable(otl_consumer main.cpp)
target_link_libraries(otl_consumer PRIVATE otl::otl)

# The C integration: nothing but the installed otl.h and otl::capi.
set(CMAKE_C_STANDARD 99)
set(CMAKE_C_STANDARD_REQUIRED ON)
add_executable(otl_consumer_c_ecu_loop ${OTL_C_EXAMPLE_DIR}/main.c ${OTL_C_EXAMPLE_DIR}/ecu_scene.c)
target_include_directories(otl_consumer_c_ecu_loop PRIVATE ${OTL_C_EXAMPLE_DIR})
target_link_libraries(otl_consumer_c_ecu_loop PRIVATE otl::capi)
