# Highway SIMD routines, one concept each: a header (declarations), a dispatch .cpp
# (foreach_target + HWY_EXPORT) and an -inl.h (per-target code), plus a scalar twin the tests
# compare against. An object library: its code goes into both engine libraries
# (engine/CMakeLists.txt), hidden.
add_library(shs_simd OBJECT
  alias.cpp
  basis.cpp
  basis_scalar.cpp
  directions.cpp
  directions_scalar.cpp
  hash.cpp
  lobe.cpp
  lobe_scalar.cpp
  recurrence.cpp
  rows.cpp
  rows_scalar.cpp
  series.cpp
  series_scalar.cpp
  skips.cpp
  skips_scalar.cpp
  tent.cpp
  tent_scalar.cpp
  targets.cpp)
target_include_directories(shs_simd PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                                            $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/engine/include>)
target_link_libraries(shs_simd PUBLIC hwy::hwy)
set_target_properties(shs_simd PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
