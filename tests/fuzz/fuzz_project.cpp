// libFuzzer target: project files (loadProject), with a round trip through saveProject.
#include "fuzz_main.h"

POSEMLS_FUZZ_TARGET("project")
