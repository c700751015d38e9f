// libFuzzer target: rig JSON (rigFromJsonText), with a round trip through rigToJsonText.
#include "fuzz_main.h"

POSEMLS_FUZZ_TARGET("rig")
