otl_add_module(orf
  SOURCES
    src/forest.cpp
    src/tree.cpp
    src/split_score.cpp
    src/compact_model.cpp
    src/checkpoint.cpp
    src/self_test.cpp
    src/forest_merge.cpp
  DEPENDS otl::core)
