find_package(yaml-cpp REQUIRED)

lcl_add_module(frontends
  SOURCES
    src/anchor.cpp
    src/fusion_params.cpp
    src/fusion_hypothesis.cpp
    src/fusion_pipeline.cpp
    src/odometry_bias.cpp
    src/scr_frames.cpp
    src/strategies/filters.cpp
    src/strategies/segment_filter.cpp
    src/strategies/selectors.cpp
    src/strategies/strategy.cpp
    src/strategies/strategy_config.cpp
  DEPENDS lcl::core lcl::factors lcl::backend lcl::io
  PRIVATE_DEPENDS yaml-cpp)
