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

# One Eigen ABI for lcl and every program that links it, whatever their -m flags: fixed-size
# members (Matrix6 in factors, nodes, results) aligned to 16 bytes, and Eigen's heap blocks
# allocated and freed by its own aligned allocator. Without this a user's -mavx or
# -march=native turns the 16-byte layout of lcl's objects into a 32- or 64-byte one on the
# user's side (wrong results, crashes), and Eigen's raising of the heap alignment then frees
# lcl's std::malloc blocks through its own allocator. A user defining these differently gets a
# macro-redefinition warning.
target_compile_definitions(lcl_core PUBLIC EIGEN_MAX_ALIGN_BYTES=16 EIGEN_MALLOC_ALREADY_ALIGNED=0)
