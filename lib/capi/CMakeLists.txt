# otl::capi: the C API (include/otl/otl.h, C99) over otl::pipeline, built with the lib/ rules
# (no exceptions, RTTI, heap or I/O).  Not part of the otl::otl umbrella: a C integration
# links otl::capi, which brings the modules it needs.  docs/c-api.md.
otl_add_module(capi
  SOURCES
    src/config.cpp
    src/pipeline.cpp
    src/model.cpp
  DEPENDS otl::pipeline
  OUTSIDE_UMBRELLA)
