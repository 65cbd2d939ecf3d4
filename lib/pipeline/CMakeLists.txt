otl_add_module(pipeline
  SOURCES
    src/pipeline_config.cpp
    src/pipeline.cpp
    src/self_test.cpp
  DEPENDS otl::core otl::cluster otl::features otl::orf otl::track otl::label)
