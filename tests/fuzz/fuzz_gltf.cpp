// libFuzzer target: .gltf files (JSON with embedded or external buffers) through loadMesh and tinygltf.
#include "fuzz_main.h"

POSEMLS_FUZZ_TARGET("gltf")
