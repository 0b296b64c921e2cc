lcl_add_module(core
  SOURCES
    src/alignment.cpp
    src/factor.cpp
    src/key.cpp
    src/noise_model.cpp
    src/robust_kernel.cpp
    src/se3.cpp
    src/so3.cpp
    src/values.cpp
  DEPENDS Eigen3::Eigen)
