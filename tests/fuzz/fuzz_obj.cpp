// libFuzzer target: OBJ files through loadMesh (the format check, then OpenMesh's reader).
#include "fuzz_main.h"

POSEMLS_FUZZ_TARGET("obj")
