// loadMesh behaviour common to every format: supported extensions, missing or odd paths,
// empty meshes, and never crashing on cut or corrupted files of any kind.

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "mesh_io_fixtures.h"

namespace fs = std::filesystem;
using posemls::Mesh;
using posemls::MeshIoError;
using namespace posemls::test::mesh_io_fixtures;

TEST(MeshIo, SupportedExtensions) {
  const auto& extensions = posemls::supportedMeshExtensions();
  for (const char* e : {".obj", ".ply", ".off", ".stl", ".gltf", ".glb"})
    EXPECT_NE(std::find(extensions.begin(), extensions.end(), e), extensions.end()) << e;
}

TEST(MeshIo, ExtensionIsCaseInsensitive) {
  const fs::path path = posemls::test::scratchDir("mesh_io_case") / "CUBE.OBJ";
  fs::copy_file(meshData("cube_quads.obj"), path);
  expectCube(posemls::loadMesh(path));
}

TEST(MeshIoErrors, MissingFile) {
  const fs::path path = posemls::test::scratchDir("mesh_io_errors_missing") / "nothing_here.obj";
  const std::string message = loadError(path);
  EXPECT_NE(message.find("nothing_here.obj"), std::string::npos) << message;
  EXPECT_NE(message.find("not found"), std::string::npos) << message;
}

TEST(MeshIoErrors, FolderIsNotAMesh) {
  const fs::path path = posemls::test::scratchDir("mesh_io_errors_folder") / "folder.obj";
  fs::create_directories(path);
  EXPECT_NE(loadError(path).find("not a regular file"), std::string::npos);
}

TEST(MeshIoErrors, UnknownExtension) {
  expectLoadError("extension", "cube.xyz", "v 0 0 0\n", {"unknown extension '.xyz'", ".obj"});
  expectLoadError("extension", "no_extension", "v 0 0 0\n", {"unknown extension"});
}

TEST(MeshIoErrors, EmptyMeshes) {
  expectLoadError("empty", "empty.obj", "", {"no vertices"});
  expectLoadError("empty", "comments.obj", "# nothing\n\ng group\n", {"no vertices"});
  expectLoadError("empty", "empty.ply",
                  "ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nproperty float y\n"
                  "property float z\nend_header\n",
                  {"no vertices"});
  expectLoadError("empty", "empty.off", "OFF\n0 0 0\n", {"no vertices"});
  expectLoadError("empty", "empty.stl", binaryStl({}), {"no vertices"});
  expectLoadError("empty", "empty_ascii.stl", "solid empty\nendsolid empty\n", {"no vertices"});
}

TEST(MeshIoErrors, NeverCrashesOnCutOrCorruptedFiles) {
  // Every prefix, and random byte changes (fixed seed), of every kind of test file either
  // loads or throws MeshIoError; nothing else escapes.
  std::vector<std::pair<std::string, std::string>> files;
  for (const char* name : {"cube_quads.obj", "cube_quads.ply", "cube_quads.off", "cube_ascii.stl", "square_and_triangle.gltf"})
    files.emplace_back(fs::path(name).extension().string(), readBytes(meshData(name)));
  files.emplace_back(".ply", cubeBinaryPly());
  const Mesh cube = posemls::loadMesh(meshData("cube_quads.obj"));
  std::vector<Corners> corners;
  for (const auto& t : cube.triangles) corners.push_back({cube.positions[t[0]], cube.positions[t[1]], cube.positions[t[2]]});
  files.emplace_back(".stl", binaryStl(corners));
  const fs::path folder = posemls::test::scratchDir("mesh_io_fuzz");
  writeGltf(oneMeshModel(cube.positions, nullptr, TINYGLTF_MODE_TRIANGLES), folder / "cube.glb", true);
  files.emplace_back(".glb", readBytes(folder / "cube.glb"));

  std::mt19937 random(7);
  std::size_t cases = 0;
  auto loadsOrThrowsMeshIoError = [&](const std::string& extension, const std::string& bytes, const std::string& what) {
    // A fresh name each time: truncating a file in place is slow on some file systems.
    const fs::path path = folder / ("case" + std::to_string(cases++) + extension);
    writeBytes(path, bytes);
    try {
      posemls::loadMesh(path);
    } catch (const MeshIoError&) {
    } catch (const std::exception& e) {
      ADD_FAILURE() << what << ": " << e.what();
    }
    fs::remove(path);
  };
  for (const auto& [extension, bytes] : files) {
    for (std::size_t size = 0; size < bytes.size(); ++size)
      loadsOrThrowsMeshIoError(extension, bytes.substr(0, size), extension + " cut at " + std::to_string(size));
    for (int round = 0; round < 200; ++round) {
      std::string changed = bytes;
      const int edits = 1 + static_cast<int>(random() % 4);
      for (int k = 0; k < edits; ++k) {
        const char pool[] = "0123456789 -.\n/eEnaif#x\0\xff";
        changed[random() % changed.size()] = (random() % 2) ? pool[random() % (sizeof pool - 1)] : static_cast<char>(random());
      }
      loadsOrThrowsMeshIoError(extension, changed, extension + " changed, round " + std::to_string(round));
    }
  }
}
