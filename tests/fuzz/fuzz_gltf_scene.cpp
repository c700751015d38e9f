// libFuzzer target: glTF scenes built from the input's choices (gltf_scene_builder.h), read
// as a mesh, a skin with its clips and a motion.
#include "fuzz_main.h"

POSEMLS_FUZZ_TARGET("gltf_scene")
