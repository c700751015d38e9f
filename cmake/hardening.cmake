# Hardening builds, selected by cache options (CMakePresets.json: "fuzz", which the ASan
# tests share, and "tsan"):
#   POSEMLS_BUILD_FUZZ      libFuzzer targets in tests/fuzz (clang only): everything that
#                           links posemls_sanitize is built with coverage instrumentation
#                           (-fsanitize=fuzzer-no-link) plus ASan and UBSan; the fuzz
#                           executables add -fsanitize=fuzzer (libFuzzer's main).
#   POSEMLS_SANITIZE_THREAD ThreadSanitizer on everything that links posemls_sanitize.
option(POSEMLS_BUILD_FUZZ "Build the libFuzzer targets in tests/fuzz (requires clang)" OFF)
option(POSEMLS_SANITIZE_THREAD "Build with ThreadSanitizer" OFF)

if(POSEMLS_BUILD_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "POSEMLS_BUILD_FUZZ needs clang (libFuzzer); configure with the 'fuzz' preset "
                        "or -DCMAKE_CXX_COMPILER=clang++ (Debian: clang-14 libclang-rt-14-dev libomp-14-dev)")
  endif()
  if(POSEMLS_SANITIZE OR POSEMLS_SANITIZE_THREAD)
    message(FATAL_ERROR "POSEMLS_BUILD_FUZZ brings its own sanitizers; turn POSEMLS_SANITIZE(_THREAD) off")
  endif()
  target_compile_options(posemls_sanitize INTERFACE -fsanitize=fuzzer-no-link,address,undefined
    -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(posemls_sanitize INTERFACE -fsanitize=address,undefined)
endif()

if(POSEMLS_SANITIZE_THREAD)
  if(POSEMLS_SANITIZE)
    message(FATAL_ERROR "ThreadSanitizer cannot be combined with AddressSanitizer (POSEMLS_SANITIZE)")
  endif()
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    # GCC's libgomp is not instrumented: its barriers look like races to TSan. clang's
    # libomp with the Archer tool (libarcher.so, OMP_TOOL_LIBRARIES) reports none of those.
    message(WARNING "POSEMLS_SANITIZE_THREAD with GCC reports false races inside libgomp; use the 'tsan' preset (clang)")
  endif()
  target_compile_options(posemls_sanitize INTERFACE -fsanitize=thread -fno-omit-frame-pointer)
  target_link_options(posemls_sanitize INTERFACE -fsanitize=thread)
endif()

# (clang before 16 cannot capture a structured binding in a lambda: core loops that hand
# a map entry to a lambda use `entry.first` / `entry.second` instead of a binding.)

# Debug builds compile a few of core's hot sources optimised anyway: the bundled figure's
# field sampling and marching cubes take minutes unoptimised under ASan, and many tests
# build the figure. Assertions stay on (-O2 without -DNDEBUG).
set(POSEMLS_FAST_DEBUG_SOURCES figure.cpp marching_cubes.cpp CACHE STRING
    "core sources compiled with -O2 even in Debug builds (the dev preset adds the hot loops)")
function(posemls_fast_debug_sources)
  get_target_property(sources posemls_core SOURCES)
  get_target_property(source_dir posemls_core SOURCE_DIR)
  foreach(source IN LISTS sources)
    get_filename_component(name "${source}" NAME)
    if(name IN_LIST POSEMLS_FAST_DEBUG_SOURCES)
      if(NOT IS_ABSOLUTE "${source}")
        set(source "${source_dir}/${source}")
      endif()
      set_property(SOURCE "${source}" DIRECTORY "${source_dir}" APPEND PROPERTY COMPILE_OPTIONS "$<$<CONFIG:Debug>:-O2>")
      if(POSEMLS_SANITIZE AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
        # GCC 12 at -O2 with ASan reports -Wuninitialized inside Eigen's AVX-512 intrinsics
        # (avx512fintrin.h), the false positive -Wno-maybe-uninitialized covers elsewhere.
        set_property(SOURCE "${source}" DIRECTORY "${source_dir}" APPEND PROPERTY COMPILE_OPTIONS "$<$<CONFIG:Debug>:-Wno-uninitialized>")
      endif()
    endif()
  endforeach()
endfunction()
cmake_language(DEFER DIRECTORY "${CMAKE_SOURCE_DIR}" CALL posemls_fast_debug_sources)
