// libFuzzer target: binary PLY records behind a valid header (fuzz_loaders.h: plyBinaryFile).
#include "fuzz_main.h"

POSEMLS_FUZZ_TARGET("ply_binary")
