// libFuzzer target: STL files, ascii and binary, through loadMesh.
#include "fuzz_main.h"

POSEMLS_FUZZ_TARGET("stl")
