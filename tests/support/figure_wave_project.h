#pragma once
// The bundled example figure_wave (examples/01_figure_wave), opened as the GUI opens it:
// the project, its mesh and a deformer with its settings (built once per process).

#include <memory>

#include "posemls/project/project.h"
#include "test_paths.h"

namespace posemls::test {

struct FigureWaveProject {
  Project project;
  Mesh mesh;
  std::unique_ptr<Deformer> deformer;
  double diagonal = 0.0;  ///< of the rest mesh's bounding box
};

inline const FigureWaveProject& figureWaveProject() {
  static const FigureWaveProject wave = [] {
    FigureWaveProject w;
    const auto path = sourceDir() / "examples" / "01_figure_wave" / "figure_wave.posemls";
    w.project = loadProject(path);
    w.mesh = loadProjectMesh(w.project, path);
    w.deformer = std::make_unique<Deformer>(w.mesh, w.project.rig.deformationHandles(), w.project.deformation);
    const auto box = boundingBox(w.mesh.positions);
    w.diagonal = double((box.max - box.min).norm());
    return w;
  }();
  return wave;
}

}  // namespace posemls::test
