# otl::features: the 61-dimensional cluster descriptor (paper Table II; docs/design/features.md).
otl_add_module(features
  SOURCES
    src/symmetric_eigen3.cpp
    src/cluster_moments.cpp
    src/slices.cpp
    src/intensity.cpp
    src/extractor.cpp
    src/self_test.cpp
  DEPENDS otl::core)
