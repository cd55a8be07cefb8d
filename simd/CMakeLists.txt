# Highway kernels: each is a header (declarations), a dispatch .cpp (foreach_target +
# HWY_EXPORT) and an -inl.h (per-target code), plus a scalar twin the tests compare against.
add_library(shs_simd STATIC
  basis.cpp
  basis_scalar.cpp
  lobe.cpp
  lobe_scalar.cpp
  recurrence.cpp)
target_include_directories(shs_simd PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(shs_simd PUBLIC hwy::hwy)
