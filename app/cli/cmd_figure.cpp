// posemls-cli figure -o OUT.(obj|ply) [--resolution N]: writes the bundled example figure.

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "commands.h"
#include "posemls/figure/figure.h"
#include "posemls/mesh/mesh.h"
#include "posemls/mesh/mesh_io.h"

namespace posemls::cli {

/// Generates the example figure (makeFigure) at the requested resolution and saves it,
/// with vertex normals, as OBJ or PLY by the output's extension. Prints one summary
/// line. Returns 0; throws UsageError for a bad option (the extension is checked before
/// the figure is built) and MeshIoError if the file cannot be written.
int runFigure(Args& args) {
  const std::filesystem::path out = args.required("-o");
  FigureOptions options;
  if (auto resolution = args.option("--resolution")) {
    options.resolution = static_cast<int>(toInteger(*resolution, "--resolution", 64, 400));
  }
  args.finish();

  std::string extension = out.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (extension != ".obj" && extension != ".ply") throw UsageError("option -o: '" + out.string() + "' must end in .obj or .ply");

  const auto start = std::chrono::steady_clock::now();
  const Mesh mesh = makeFigure(options);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::vector<Eigen::Vector3f> normals;
  computeVertexNormals(mesh.positions, mesh.triangles, normals);
  saveMesh(mesh, out, &normals);
  std::printf("wrote %s: %zu vertices, %zu triangles (resolution %d, generated in %.0f ms)\n", out.string().c_str(),
              mesh.vertexCount(), mesh.faceCount(), options.resolution, 1000.0 * seconds);
  return 0;
}

}  // namespace posemls::cli
