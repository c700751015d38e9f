# Project-wide compile settings through INTERFACE targets, not global flags.
add_library(posemls_warnings INTERFACE)
target_compile_options(posemls_warnings INTERFACE
  $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic -Wno-unused-parameter>
  # Designated initialisers leave defaulted fields out on purpose.
  $<$<CXX_COMPILER_ID:GNU,Clang>:-Wno-missing-field-initializers>
  # GCC 12 reports false positives inside Eigen's vectorised code.
  $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>
  # GCC 12's -Wrestrict misfires inside std::string's operator+ (GCC bug 105651).
  $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>)

add_library(posemls_optimise INTERFACE)
if(POSEMLS_NATIVE)
  # 512-bit vectors where the CPU has them: the per-frame kernels are compute-bound at
  # mesh sizes that fit in cache (measured 1.27x on the exact rigid fit); no effect elsewhere.
  target_compile_options(posemls_optimise INTERFACE
    $<$<CXX_COMPILER_ID:GNU,Clang>:-march=native -mprefer-vector-width=512>)
endif()
# -fno-math-errno lets sqrt vectorise in the per-frame kernels (we never read errno).
target_compile_options(posemls_optimise INTERFACE
  $<$<AND:$<CXX_COMPILER_ID:GNU,Clang>,$<CONFIG:Release>>:-O3>
  $<$<CXX_COMPILER_ID:GNU,Clang>:-fno-math-errno>)

add_library(posemls_sanitize INTERFACE)
if(POSEMLS_SANITIZE)
  target_compile_options(posemls_sanitize INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(posemls_sanitize INTERFACE -fsanitize=address,undefined)
endif()

# Hardening builds (issue 9): libFuzzer targets and ThreadSanitizer, both through the
# same posemls_sanitize INTERFACE target every library and test links.
include(${CMAKE_CURRENT_LIST_DIR}/hardening.cmake)
