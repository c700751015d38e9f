#include "commands.h"
namespace posemls::cli { int runFigure(Args&) { return 1; } }
