// libFuzzer target: whole PLY files, ascii and binary, through loadMesh (header grammar and data).
#include "fuzz_main.h"

POSEMLS_FUZZ_TARGET("ply")
