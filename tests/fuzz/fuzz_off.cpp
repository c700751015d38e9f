// libFuzzer target: OFF files through loadMesh.
#include "fuzz_main.h"

POSEMLS_FUZZ_TARGET("off")
