lcl_add_module(sim
  SOURCES
    src/drift_model.cpp
    src/scr_burst_schedule.cpp
    src/scr_error_model.cpp
    src/scr_profiles.cpp
    src/trajectory_error.cpp
  DEPENDS lcl::core)
