// posemls-cli deform MESH --rig RIG.json --pose POSE.json [--mode M] [--distance D] [--alpha A] [--falloff F] [--band B]
// [--frame-weight W] [--reach R] -o OUT

#include <chrono>
#include <iostream>

#include "commands.h"
#include "deform_options.h"
#include "posemls/animation/pose_evaluation.h"
#include "posemls/mesh/mesh_io.h"
#include "posemls/mls/deformer.h"
#include "posemls/rig/rig_io.h"
#include "posemls/rig/rig_ops.h"
#include "progress_printer.h"

namespace posemls::cli {

int runDeform(Args& args) {
  const DeformOptionArgs posing = DeformOptionArgs::read(args);
  const std::string outPath = args.required("-o");
  const std::string meshPath = args.positional("MESH");
  args.finish();

  const auto [mesh, rig, options, pose] = posing.load(meshPath);

  const auto start = std::chrono::steady_clock::now();
  ProgressPrinter progress("weights");
  const Deformer deformer(mesh, rig.deformationHandles(), options, progress.callback());
  progress.done();
  const auto weighted = std::chrono::steady_clock::now();
  Mesh deformed = mesh;
  deformPose(deformer, rig, pose, deformed.positions);
  const auto end = std::chrono::steady_clock::now();
  std::vector<Eigen::Vector3f> normals;
  computeVertexNormals(deformed.positions, deformed.triangles, normals);
  saveMesh(deformed, outPath, &normals);

  using ms = std::chrono::duration<double, std::milli>;
  std::cout << "deformed " << mesh.vertexCount() << " vertices with " << rig.handles.size() << " handles ("
            << modeName(options.mode) << ", " << distanceName(options.weights.distance) << ", "
            << falloffName(options.weights.falloff) << " falloff, alpha " << options.weights.alpha << "): weights "
            << ms(weighted - start).count() << " ms, deform " << ms(end - weighted).count() << " ms -> " << outPath << "\n";
  return 0;
}

}  // namespace posemls::cli
