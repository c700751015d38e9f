#pragma once
// One function per posemls-cli command; each returns the process exit code.

#include "cli_args.h"

namespace posemls::cli {

int runInfo(Args& args);    ///< posemls-cli info MESH [--json]
int runFigure(Args& args);  ///< posemls-cli figure -o OUT.(obj|ply)
int runDeform(Args& args);  ///< posemls-cli deform MESH --rig RIG --pose POSE -o OUT

}  // namespace posemls::cli
