# Platform glue, linked by executables only (lib/ never depends on a port).
if(OTL_BAREMETAL)
  add_subdirectory(baremetal)
else()
  add_subdirectory(posix)
endif()
