#pragma once
// One function per posemls-cli command; each returns the process exit code.

#include "cli_args.h"

namespace posemls::cli {

int runInfo(Args& args);    ///< posemls-cli info MESH [--json]
int runFigure(Args& args);  ///< posemls-cli figure -o OUT.(obj|ply)

}  // namespace posemls::cli
