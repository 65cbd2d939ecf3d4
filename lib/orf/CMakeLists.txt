otl_add_module(orf
  SOURCES
    src/forest.cpp
    src/tree.cpp
    src/split_score.cpp
    src/compact_model.cpp
    src/checkpoint.cpp
    src/self_test.cpp
    src/forest_merge.cpp
    src/format_version.cpp
  DEPENDS otl::core)
