#pragma once
// The bundled figure at a coarse resolution with its rig and a deformer: a small, real
// character for export and GUI tests (built once per process).

#include <memory>

#include "posemls/figure/figure.h"
#include "posemls/mls/deformer.h"
#include "posemls/rig/rig_io.h"
#include "test_paths.h"

namespace posemls::test {

struct FigureScene {
  Mesh mesh;
  Rig rig;
  std::unique_ptr<Deformer> deformer;
  double diagonal = 0.0;  ///< of the rest mesh's bounding box
};

/// The figure at marching-cubes resolution 64 with rigs/figure.json.
inline const FigureScene& smallFigureScene() {
  static const FigureScene scene = [] {
    FigureScene s;
    FigureOptions options;
    options.resolution = 64;
    s.mesh = makeFigure(options);
    s.rig = loadRig(sourceDir() / "rigs" / "figure.json");
    s.deformer = std::make_unique<Deformer>(s.mesh, s.rig.deformationHandles());
    const auto box = boundingBox(s.mesh.positions);
    s.diagonal = double((box.max - box.min).norm());
    return s;
  }();
  return scene;
}

}  // namespace posemls::test
