# A tiny downstream project: finds an installed otl and links otl::otl, the way an ECU
# integration would.  tests/consumer.cmake installs the build and drives this project.
cmake_minimum_required(VERSION 3.25)
project(otl_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(otl 0.2 REQUIRED)

add_executable(otl_consumer main.cpp)
target_link_libraries(otl_consumer PRIVATE otl::otl)
