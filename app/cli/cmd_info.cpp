#include "commands.h"
namespace posemls::cli { int runInfo(Args&) { return 1; } }
