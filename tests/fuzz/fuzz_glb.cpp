// libFuzzer target: .glb files (binary container) through loadMesh and tinygltf.
#include "fuzz_main.h"

POSEMLS_FUZZ_TARGET("glb")
