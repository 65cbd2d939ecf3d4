otl_add_module(label
  SOURCES
    src/camera.cpp
    src/annotator.cpp
    src/discriminator.cpp
    src/sample_batch.cpp
    src/sample_selector.cpp
    src/size_template.cpp
    src/self_test.cpp
  DEPENDS otl::core otl::cluster otl::track)
