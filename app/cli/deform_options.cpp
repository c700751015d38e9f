#include "deform_options.h"

#include "posemls/mesh/mesh_io.h"
#include "posemls/rig/rig_io.h"
#include "posemls/rig/rig_ops.h"

namespace posemls::cli {

DeformOptionArgs DeformOptionArgs::read(Args& args) {
  DeformOptionArgs o;
  o.rigPath = args.required("--rig");
  o.posePath = args.required("--pose");
  if (auto name = args.option("--mode")) o.mode = modeFromName(*name);
  if (auto name = args.option("--distance")) o.distance = distanceFromName(*name);
  if (auto name = args.option("--falloff")) o.falloff = falloffFromName(*name);
  if (auto value = args.option("--alpha")) o.alpha = toFloat(*value, "--alpha");
  if (auto value = args.option("--band")) o.band = toFloat(*value, "--band");
  if (auto value = args.option("--frame-weight")) o.frameWeight = toFloat(*value, "--frame-weight");
  if (auto value = args.option("--reach")) o.reach = toFloat(*value, "--reach");
  if (auto value = args.option("--cutoff")) o.cutoff = toFloat(*value, "--cutoff");
  return o;
}

DeformOptions DeformOptionArgs::resolve(const Rig& rig) const {
  DeformOptions options;
  options.weights = weightOptionsFor(rig, options.weights);
  if (mode) options.mode = *mode;
  if (distance) options.weights.distance = *distance;
  if (falloff) options.weights.falloff = *falloff;
  if (alpha) options.weights.alpha = *alpha;
  if (band) options.weights.band = *band;
  if (frameWeight) options.frameWeight = *frameWeight;
  if (reach) options.weights.reach = *reach;
  if (cutoff) options.weights.cutoff = *cutoff;
  return options;
}

PosingInputs DeformOptionArgs::load(const std::string& meshPath) const {
  PosingInputs in;
  in.mesh = loadMesh(meshPath);
  in.rig = loadRig(rigPath);
  in.options = resolve(in.rig);
  in.pose = loadPose(posePath, in.rig);
  return in;
}

}  // namespace posemls::cli
