#pragma once
// What every posing command reads: --rig, --pose and the deformer options --mode,
// --distance, --alpha, --falloff, --band, --frame-weight, --reach, --cutoff. The rig's own "settings" sit
// between the defaults and these options.

#include <optional>
#include <string>

#include "cli_args.h"
#include "posemls/mesh/mesh.h"
#include "posemls/mls/deformer.h"
#include "posemls/rig/pose.h"
#include "posemls/rig/rig.h"

namespace posemls::cli {

/// A posing command's files, loaded, and the options it deforms with.
struct PosingInputs {
  Mesh mesh;
  Rig rig;
  DeformOptions options;
  Pose pose;
};

struct DeformOptionArgs {
  std::string rigPath, posePath;
  std::optional<TransformMode> mode;
  std::optional<DistanceType> distance;
  std::optional<Falloff> falloff;
  std::optional<float> alpha, band, frameWeight, reach, cutoff;

  /// Reads --rig, --pose (both required) and the options (before args.finish()).
  static DeformOptionArgs read(Args& args);
  /// The defaults, then the rig's settings, then the command line's options.
  DeformOptions resolve(const Rig& rig) const;
  /// Loads the mesh, the rig and the pose and resolves the options.
  PosingInputs load(const std::string& meshPath) const;
};

}  // namespace posemls::cli
