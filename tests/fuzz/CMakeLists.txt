# libFuzzer targets, one per loader (POSEMLS_BUILD_FUZZ, clang; the "fuzz" preset).
# scripts/run-fuzz.sh builds and runs them; tests/core/robustness/test_fuzz_regressions.cpp replays
# corpus/ and tests/data/fuzz_regressions/ through the same code (fuzz_loaders.h) in
# every build.
set(POSEMLS_FUZZ_TARGETS obj ply ply_binary off stl gltf glb gltf_scene rig pose project)

# tinygltf's parser, instrumented (see the file).
add_library(posemls_fuzz_tinygltf OBJECT tinygltf_instrumented.cpp)
target_link_libraries(posemls_fuzz_tinygltf PRIVATE TinyGLTF::TinyGLTF nlohmann_json::nlohmann_json posemls_sanitize)
# Third-party code: its own warnings are not ours to fix.
target_compile_options(posemls_fuzz_tinygltf PRIVATE -w)

set(fuzz_executables)
foreach(target IN LISTS POSEMLS_FUZZ_TARGETS)
  add_executable(fuzz_${target} fuzz_${target}.cpp $<TARGET_OBJECTS:posemls_fuzz_tinygltf>)
  target_link_libraries(fuzz_${target} PRIVATE posemls::core TinyGLTF::TinyGLTF nlohmann_json::nlohmann_json
    posemls_warnings posemls_optimise posemls_sanitize)
  target_compile_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  list(APPEND fuzz_executables fuzz_${target})
endforeach()
add_custom_target(fuzz_all DEPENDS ${fuzz_executables})
