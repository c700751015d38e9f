// libFuzzer target: pose JSON (poseFromJsonText) against a small fixed rig, with a round trip.
#include "fuzz_main.h"

POSEMLS_FUZZ_TARGET("pose")
