otl_add_module(track
  SOURCES
    src/motion_model.cpp
    src/ukf.cpp
    src/imm_pda.cpp
    src/tracker_config.cpp
    src/tracker.cpp
    src/self_test.cpp
  DEPENDS otl::core)
