find_package(GTest REQUIRED)
include(GoogleTest)

# Paths the tests read: the repository's own data and the read-only ../shared beside it.
set(POSEMLS_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared" CACHE PATH "The shared test meshes and method notes")
add_library(posemls_test_paths INTERFACE)
target_compile_definitions(posemls_test_paths INTERFACE
  POSEMLS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  POSEMLS_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  POSEMLS_SHARED_DIR="${POSEMLS_SHARED_DIR}"
  POSEMLS_BINARY_DIR="${PROJECT_BINARY_DIR}"
  POSEMLS_CLI="$<TARGET_FILE:posemls-cli>")
target_include_directories(posemls_test_paths INTERFACE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/support)
# Kernel tests reach core's private headers (core/src) on purpose.
target_include_directories(posemls_test_paths INTERFACE ${PROJECT_SOURCE_DIR}/core/src)

# Unit tests of core: tests/core/<subsystem>/ mirrors core/src/<subsystem>/ (robustness/
# holds the cross-cutting hostile-input, data-loss, soak and fuzz-regression tests).
file(GLOB_RECURSE core_test_sources CONFIGURE_DEPENDS core/*.cpp)
if(POSEMLS_SANITIZE_THREAD)
  # ThreadSanitizer runs only the tests of the threaded code (the tsan preset's filter):
  # the files that hold them, not minutes of compiling the rest for nothing.
  set(core_test_sources core/export/test_gltf_export.cpp core/export/test_morph_targets.cpp
    core/mesh/test_mesh_orientation.cpp core/mesh/test_display_proxy_mesh.cpp core/mls/test_deformer.cpp core/mls/test_deformer_range.cpp
    core/mls/test_weights.cpp core/mls/test_shortest_paths.cpp core/robustness/test_data_loss.cpp
    core/robustness/test_soak.cpp)
endif()
add_executable(posemls_core_tests ${core_test_sources})
target_link_libraries(posemls_core_tests PRIVATE posemls::core posemls_test_paths GTest::gtest_main
  nlohmann_json::nlohmann_json TinyGLTF::TinyGLTF posemls_warnings posemls_optimise posemls_sanitize)
posemls_precompile_headers(posemls_core_tests GTEST)
gtest_discover_tests(posemls_core_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS core)
# GCC 12 warns about _mm512_undefined_pd inside its own AVX-512 header, reached through
# Eigen's vectorised max in the double-precision reference fit: a false positive.
set_source_files_properties(core/mls/test_rotation_fit.cpp PROPERTIES COMPILE_OPTIONS $<$<CXX_COMPILER_ID:GNU>:-Wno-uninitialized>)

# End-to-end tests of posemls-cli: they run the real executable on real files.
file(GLOB cli_test_sources CONFIGURE_DEPENDS cli/*.cpp)
if(NOT cli_test_sources)
  message(FATAL_ERROR "tests/cli has no tests")
endif()
add_executable(posemls_cli_tests ${cli_test_sources})
# posemls_optimise: the tests share Eigen types with core (alignment depends on -march).
target_link_libraries(posemls_cli_tests PRIVATE posemls::core posemls_test_paths GTest::gtest_main
  nlohmann_json::nlohmann_json TinyGLTF::TinyGLTF posemls_warnings posemls_optimise posemls_sanitize)
add_dependencies(posemls_cli_tests posemls-cli)
posemls_precompile_headers(posemls_cli_tests GTEST)
gtest_discover_tests(posemls_cli_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS cli)

if(POSEMLS_BUILD_GUI AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/gui/CMakeLists.txt)
  add_subdirectory(gui)
endif()
# libFuzzer targets (POSEMLS_BUILD_FUZZ, the "fuzz" preset; see cmake/hardening.cmake).
if(POSEMLS_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()
if(POSEMLS_BUILD_BENCH AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
