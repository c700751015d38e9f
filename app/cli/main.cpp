// posemls-cli: batch posing, baking and export over the same core as the GUI.

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <iostream>
#include <map>
#include <string>

#include "commands.h"
#include "posemls/base/errors.h"
#include "posemls/base/progress.h"
#include "progress_printer.h"

namespace {

const char* kUsage = R"(usage: posemls-cli COMMAND [ARGS]

commands:
  info MESH [--json]             validation report, orientation, up axis of a mesh (OBJ, PLY, OFF, STL, glTF, GLB)
  figure -o OUT.(obj|ply) [--resolution N]
                                 write the bundled example figure
  deform MESH --rig RIG.json --pose POSE.json -o OUT.(obj|ply)
         [--mode rigid|rigid-fast|similarity|affine] [--distance euclidean|topological] [--alpha A]
         [--falloff surface|focal|heat] [--band B] [--frame-weight W] [--reach R] [--cutoff C]
                                 deform a mesh by a pose (same vertex order and count)
  rigidity MESH --rig RIG.json --pose POSE.json [--json] [the deform options]
                                 how far each posed part follows its bone, the part's own
                                 edge change, the mesh's edge change and flipped triangles
  fit-rig MESH --template RIG.json -o OUT.json [--up auto|+y|+z|...] [--markers MARKERS.json] [--name NAME]
                                 fit a template rig (rigs/biped.json, ...) into a mesh
  new-project MESH|figure --rig RIG.json|skin -o PROJECT [--up auto|+y|+z|...] [--flip auto|yes|no]
                                 a project over a mesh file (or the bundled figure)
  key PROJECT --handle NAME --frame F [--rotate-deg X Y Z] [--translate X Y Z]
      [--scale S | --scale-along-across A B] [--interpolation constant|linear|bezier] [--delete]
      [--at X Y Z] [--blend W]   (NAME an IK chain's target CHAIN, its CHAIN.pole or CHAIN.blend)
                                 insert (or delete) keys in the project's active clip
  clip PROJECT [--fps F] [--start F] [--end F] [--loop on|off] [--current-frame F] [--bake-ik]
                                 the active clip's playback range (and the frame a project opens on);
                                 --bake-ik bakes the IK chains into FK keys (blend 0)
  sample PROJECT (--time SECONDS | --frame N) [--clip NAME] -o OUT.(obj|ply)
                                 the deformed mesh at that time
  import-motion PROJECT MOTION.(bvh|glb|gltf) [--clip NAME] [--map MAP.json] [--name CLIP] [--plant-feet]
                                 a motion capture (or a glTF skin's animation --clip) onto the
                                 project's rig, as a new clip; --plant-feet holds planted feet with IK
  export PROJECT -o OUT.(glb|gltf) [--targets per-frame|compressed] [--max-error E]
         [--frame-step N] [--no-normals] [--handles] [--max-targets N]
                                 bake every clip as a glTF 2.0 morph-target animation;
                                 E is a fraction of the bounding-box diagonal (default 1e-3),
                                 N targets at most (default 256; 0: no limit)
         [--skin [--influences 4|8] [--correctives none|compressed]]
                                 --skin: the handles as a glTF skin's joints, weights fitted
                                 to the frames, corrective targets within E for the rest
)";

}  // namespace

int main(int argc, char** argv) {
  using namespace posemls::cli;
  const std::map<std::string, std::function<int(Args&)>> commands = {
      {"info", runInfo},      {"figure", runFigure},          {"deform", runDeform}, {"rigidity", runRigidity},
      {"fit-rig", runFitRig}, {"new-project", runNewProject}, {"key", runKey},       {"clip", runClip},
      {"sample", runSample},  {"export", runExport},          {"import-motion", runImportMotion},
  };
  if (argc < 2 || std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h") {
    std::fputs(kUsage, argc < 2 ? stderr : stdout);
    return argc < 2 ? 2 : 0;
  }
  auto command = commands.find(argv[1]);
  if (command == commands.end()) {
    std::cerr << "posemls-cli: unknown command '" << argv[1] << "'\n" << kUsage;
    return 2;
  }
  Args args(std::vector<std::string>(argv + 2, argv + argc));
  // Ctrl+C once: the running work stops at its next progress report; twice: at once.
  std::signal(SIGINT, [](int) {
    if (posemls::cli::gInterrupted) std::_Exit(130);
    posemls::cli::gInterrupted = 1;
  });
  try {
    return command->second(args);
  } catch (const posemls::Cancelled&) {
    std::cerr << "posemls-cli " << argv[1] << ": cancelled\n";
    return 130;
  } catch (const UsageError& e) {
    std::cerr << "posemls-cli " << argv[1] << ": " << e.what() << "\n" << kUsage;
    return 2;
  } catch (const posemls::Error& e) {
    std::cerr << "posemls-cli " << argv[1] << ": error: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "posemls-cli " << argv[1] << ": unexpected error: " << e.what() << "\n";
    return 1;
  }
}
