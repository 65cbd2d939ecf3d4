# otl::report: the replay's host-side reporting (metrics, JSON, bird's-eye-view PNG, SVG charts,
# index.html, progress line).  Host C++17 with the STL and files; never linked into lib/.
# Pictures use Debian's libstb-dev headers (stb_image_write, stb_easy_font), found here as
# plain headers: only /usr/include/stb goes on the include path, so cross builds do not see
# the host's /usr/include.
find_path(OTL_STB_INCLUDE_DIR stb_image_write.h PATHS /usr/include/stb NO_CMAKE_FIND_ROOT_PATH NO_DEFAULT_PATH)
if(NOT OTL_STB_INCLUDE_DIR)
  message(STATUS "otl::report: libstb-dev headers not found (apt install libstb-dev): report library skipped")
  return()
endif()
add_library(otl_report STATIC
  src/metrics.cpp
  src/json.cpp
  src/bev.cpp
  src/png.cpp
  src/svg.cpp
  src/html.cpp
  src/progress.cpp
  src/summary.cpp
  src/exports.cpp)
add_library(otl::report ALIAS otl_report)
set_target_properties(otl_report PROPERTIES EXPORT_NAME report OUTPUT_NAME otl_report)
target_include_directories(otl_report PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(otl_report SYSTEM PUBLIC ${OTL_STB_INCLUDE_DIR})
target_link_libraries(otl_report PUBLIC otl::core otl::port_posix)
otl_apply_flags(otl_report)
