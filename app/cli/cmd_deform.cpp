// posemls-cli deform MESH --rig RIG.json --pose POSE.json [--mode M] [--distance D] [--alpha A] -o OUT

#include <chrono>
#include <iostream>

#include "commands.h"
#include "posemls/mesh/mesh_io.h"
#include "posemls/mls/deformer.h"
#include "posemls/rig/rig_io.h"
#include "posemls/rig/rig_ops.h"
#include "progress_printer.h"

namespace posemls::cli {

int runDeform(Args& args) {
  const std::string rigPath = args.required("--rig");
  const std::string posePath = args.required("--pose");
  const std::string outPath = args.required("-o");
  DeformOptions options;
  if (auto mode = args.option("--mode")) options.mode = modeFromName(*mode);
  std::optional<DistanceType> distance;
  if (auto name = args.option("--distance")) distance = distanceFromName(*name);
  std::optional<float> alpha;
  if (auto value = args.option("--alpha")) alpha = float(toNumber(*value, "--alpha"));
  const std::string meshPath = args.positional("MESH");
  args.finish();

  const Mesh mesh = loadMesh(meshPath);
  const Rig rig = loadRig(rigPath);
  // The rig's own "settings" first, then the command line's.
  options.weights = weightOptionsFor(rig, options.weights);
  if (distance) options.weights.distance = *distance;
  if (alpha) options.weights.alpha = *alpha;
  const Pose pose = loadPose(posePath, rig);

  const auto start = std::chrono::steady_clock::now();
  ProgressPrinter progress("weights");
  Deformer deformer(mesh, rig, options, progress.callback());
  progress.done();
  const auto weighted = std::chrono::steady_clock::now();
  Mesh deformed = mesh;
  deformer.deform(poseRig(rig, pose), deformed.positions);
  const auto end = std::chrono::steady_clock::now();
  std::vector<Eigen::Vector3f> normals;
  computeVertexNormals(deformed.positions, deformed.triangles, normals);
  saveMesh(deformed, outPath, &normals);

  using ms = std::chrono::duration<double, std::milli>;
  std::cout << "deformed " << mesh.vertexCount() << " vertices with " << rig.handles.size() << " handles ("
            << modeName(options.mode) << ", " << distanceName(options.weights.distance) << ", alpha "
            << options.weights.alpha << "): weights " << ms(weighted - start).count() << " ms, deform "
            << ms(end - weighted).count() << " ms -> " << outPath << "\n";
  return 0;
}

}  // namespace posemls::cli
