#pragma once
// One function per posemls-cli command; each returns the process exit code.

#include "cli_args.h"

namespace posemls::cli {

int runInfo(Args& args);        ///< posemls-cli info MESH [--json]
int runFigure(Args& args);      ///< posemls-cli figure -o OUT.(obj|ply)
int runDeform(Args& args);      ///< posemls-cli deform MESH --rig RIG --pose POSE -o OUT
int runRigidity(Args& args);    ///< posemls-cli rigidity MESH --rig RIG --pose POSE [--json] ...
int runFitRig(Args& args);      ///< posemls-cli fit-rig MESH --template RIG -o OUT [--up AXIS] [--markers FILE] [--name NAME]
int runNewProject(Args& args);  ///< posemls-cli new-project MESH --rig RIG -o PROJECT
int runKey(Args& args);         ///< posemls-cli key PROJECT --handle NAME --frame F ...
int runClip(Args& args);        ///< posemls-cli clip PROJECT [--fps F] [--start F] [--end F] [--loop on|off] [--current-frame F]
int runSample(Args& args);      ///< posemls-cli sample PROJECT (--time S | --frame N) -o OUT
int runImportMotion(Args& args);  ///< posemls-cli import-motion PROJECT MOTION.bvh [--map MAP.json] [--name CLIP]
int runExport(Args& args);      ///< posemls-cli export PROJECT -o OUT.(glb|gltf) [--targets ...] ...

}  // namespace posemls::cli
