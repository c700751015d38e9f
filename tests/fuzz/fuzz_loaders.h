#pragma once
// One function per fuzz target: feeds bytes to a loader exactly as a user's file would
// reach it, then checks what a successful load promises. Shared by the libFuzzer targets
// (fuzz_<target>.cpp) and by the regression test, which replays the seed corpus and
// every input a fuzz run ever crashed on (tests/core/robustness/test_fuzz_regressions.cpp).
//
// A rejected input throws posemls::Error: that is the loader working. Anything else is
// a bug: another exception type (std::out_of_range, nlohmann's type_error, bad_alloc...)
// or a broken promise, thrown here as InvariantViolation.

#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <exception>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "gltf_scene_builder.h"
#include "posemls/animation/animation.h"
#include "posemls/base/errors.h"
#include "posemls/import/gltf_skin.h"
#include "posemls/import/motion_capture.h"
#include "posemls/mesh/mesh_io.h"
#include "posemls/mesh/mesh_report.h"
#include "posemls/project/project.h"
#include "posemls/rig/rig_io.h"

namespace posemls::fuzz {

/// A loaded file broke a promise of its loader (a bug, unlike posemls::Error).
class InvariantViolation : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

/// The fuzz targets, one per loader and format (PLY twice: whole files, and binary data
/// behind a valid header).
inline const std::vector<std::string>& targetNames() {
  static const std::vector<std::string> names = {"obj", "ply",  "ply_binary", "off",     "stl",
                                                 "gltf", "glb", "gltf_scene", "rig", "pose", "project"};
  return names;
}

/// Where inputs are written: files named input.<ext> in one folder, rewritten per run.
class InputFolder {
 public:
  explicit InputFolder(std::filesystem::path folder) : folder_(std::move(folder)) {
    std::filesystem::create_directories(folder_);
  }
  /// A folder of this process's own in /dev/shm (or the system's temporary folder).
  static InputFolder forProcess() {
    std::filesystem::path base = "/dev/shm";
    std::error_code error;
    if (!std::filesystem::is_directory(base, error)) base = std::filesystem::temp_directory_path();
    return InputFolder(base / ("posemls-fuzz-" + std::to_string(::getpid())));
  }
  const std::filesystem::path& folder() const { return folder_; }
  std::filesystem::path write(std::string_view bytes, const std::string& extension) const {
    const std::filesystem::path path = folder_ / ("input" + extension);
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.close();
    if (!out) throw std::runtime_error("fuzz harness: cannot write " + path.string());
    return path;
  }

 private:
  std::filesystem::path folder_;
};

inline void require(bool condition, const std::string& what) {
  if (!condition) throw InvariantViolation(what);
}

/// What loadMesh promises of a mesh it returns (mesh_io.h), and that the validation
/// report (posemls-cli info) can be made of it.
inline void checkMesh(const Mesh& mesh) {
  require(!mesh.positions.empty(), "loadMesh returned a mesh without vertices");
  for (const auto& p : mesh.positions) require(p.allFinite(), "loadMesh returned a non-finite position");
  for (const auto& t : mesh.triangles)
    for (const std::uint32_t v : t) require(v < mesh.positions.size(), "loadMesh returned an index out of range");
  (void)formatReport(reportMesh(mesh));
}

inline void fuzzMesh(const InputFolder& files, std::string_view bytes, const std::string& extension) {
  checkMesh(loadMesh(files.write(bytes, extension)));
}

/// The ply_binary target: binary data behind one of a few valid headers, so that the
/// fuzzer spends its time on the records. Byte 0 picks the header, bytes 1 and 2 the
/// vertex and face counts it declares; the rest is the data.
inline std::string plyBinaryFile(std::string_view bytes) {
  static const char* const kVertexProperties[] = {
      "property float x\nproperty float y\nproperty float z\n",
      "property double x\nproperty double y\nproperty double z\n",
      "property float x\nproperty float y\nproperty float z\nproperty float nx\nproperty float ny\nproperty float nz\n",
      "property uchar red\nproperty float x\nproperty float y\nproperty float z\n",
  };
  static const char* const kFaceLists[] = {"uchar int", "uchar uint", "int int", "uint16 ushort", "uchar uchar"};
  const unsigned char selector = bytes.empty() ? 0 : static_cast<unsigned char>(bytes[0]);
  const unsigned vertices = bytes.size() > 1 ? static_cast<unsigned char>(bytes[1]) : 3;
  const unsigned faces = bytes.size() > 2 ? static_cast<unsigned char>(bytes[2]) : 1;
  const bool bigEndian = selector & 1;
  const char* vertex = kVertexProperties[(selector >> 1) % 4];
  const char* list = kFaceLists[(selector >> 3) % 5];
  const bool extraElement = (selector >> 6) & 1;  // an element after the faces (not read)
  std::string file = "ply\nformat ";
  file += bigEndian ? "binary_big_endian" : "binary_little_endian";
  file += " 1.0\nelement vertex " + std::to_string(vertices) + "\n" + vertex;
  file += "element face " + std::to_string(faces) + "\nproperty list " + list + " vertex_indices\n";
  if (extraElement) file += "element edge 1\nproperty int vertex1\nproperty int vertex2\n";
  file += "end_header\n";
  if (bytes.size() > 3) file.append(bytes.substr(3));
  return file;
}

/// The rig every pose input is read against: a point root and two bones.
inline const Rig& poseTestRig() {
  static const Rig rig = rigFromJsonText(R"({"format": "posemls-rig", "version": 1, "name": "fuzz", "handles": [
      {"name": "root", "type": "point", "position": [0, 0, 0], "radius": 0.1},
      {"name": "arm.L", "type": "ellipsoid", "head": [0, 1, 0], "tail": [1, 1, 0], "radius": 0.1, "parent": "root"},
      {"name": "arm.R", "type": "ellipsoid", "head": [0, 1, 0], "tail": [-1, 1, 0], "radius": 0.1, "parent": "root"}]})",
                                         "fuzz-rig.json");
  return rig;
}

/// A rig that loads writes back to text that loads to the same handles.
inline void checkRigRoundTrip(const Rig& rig) {
  validateRig(rig, "fuzz: loaded rig");
  const Rig again = rigFromJsonText(rigToJsonText(rig), "fuzz: round trip");
  require(again.handles.size() == rig.handles.size(), "a loaded rig does not survive rigToJsonText");
  for (std::size_t i = 0; i < rig.handles.size(); ++i)
    require(again.handles[i].name == rig.handles[i].name && again.handles[i].parent == rig.handles[i].parent,
            "a loaded rig's handle changed in rigToJsonText");
}

inline void fuzzRig(std::string_view bytes) { checkRigRoundTrip(rigFromJsonText(std::string(bytes), "fuzz.json")); }

inline void fuzzPose(std::string_view bytes) {
  const Rig& rig = poseTestRig();
  const Pose pose = poseFromJsonText(std::string(bytes), rig, "fuzz-pose.json");
  require(pose.locals.size() == rig.handles.size(), "a loaded pose has the wrong size");
  for (const auto& l : pose.locals)
    require(l.translation.allFinite() && l.rotation.coeffs().allFinite() && l.scale.allFinite() && l.scale.minCoeff() > 0,
            "a loaded pose has a non-finite or non-positive value");
  (void)poseFromJsonText(poseToJsonText(pose, rig), rig, "fuzz: round trip");
  (void)poseRig(rig, pose);
}

/// A project that loads can be saved and loaded again (the GUI's open, then save).
inline void fuzzProject(const InputFolder& files, std::string_view bytes) {
  const Project project = loadProject(files.write(bytes, ".posemls"));
  require(!project.clips.empty(), "a loaded project has no clip");
  require(project.activeClip >= 0 && std::size_t(project.activeClip) < project.clips.size(),
          "a loaded project's active clip is out of range");
  checkRigRoundTrip(project.rig);
  const std::filesystem::path again = files.folder() / "roundtrip.posemls";
  saveProject(project, again);
  const Project reloaded = loadProject(again);
  require(reloaded.clips.size() == project.clips.size() && reloaded.rig.handles.size() == project.rig.handles.size(),
          "a loaded project does not survive saveProject");
}

/// The glTF the choices in `bytes` build (gltf_scene_builder.h), written as
/// <folder>/scene/input.gltf beside the side files it may name (input.bin, pipe.bin a FIFO,
/// link.bin a symlink out of the folder, ../outside.bin). Returns its path.
inline std::filesystem::path writeGltfScene(const InputFolder& files, std::string_view bytes) {
  const std::filesystem::path dir = files.folder() / "scene";
  if (!std::filesystem::exists(dir / "pipe.bin")) {
    std::filesystem::create_directories(dir / "sub");
    const SceneBlob blob;
    std::ofstream(dir / "input.bin", std::ios::binary).write(reinterpret_cast<const char*>(blob.bytes.data()), std::streamsize(blob.bytes.size()));
    std::ofstream(files.folder() / "outside.bin", std::ios::binary).write(reinterpret_cast<const char*>(blob.bytes.data()), std::streamsize(blob.bytes.size()));
    std::error_code ignored;
    std::filesystem::create_symlink("../outside.bin", dir / "link.bin", ignored);
    ::mkfifo((dir / "pipe.bin").c_str(), 0600);
  }
  const std::filesystem::path path = dir / "input.gltf";
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << buildGltfScene(bytes);
  return path;
}

/// The gltf_scene target: the glTF writeGltfScene makes read as a mesh, as a skin with its
/// clips and as a motion. Each reader must succeed with what it promises or refuse with
/// posemls::Error; the first refusal is rethrown once all three have run.
inline void fuzzGltfScene(const InputFolder& files, std::string_view bytes) {
  const std::filesystem::path path = writeGltfScene(files, bytes);
  std::exception_ptr refused;
  const auto attempt = [&](const auto& read) {
    try {
      read();
    } catch (const Error&) {
      if (!refused) refused = std::current_exception();
    }
  };
  attempt([&] { checkMesh(loadMesh(path)); });
  attempt([&] {
    if (!gltfHasSkin(path)) return;
    const SkinImport skin = importGltfSkin(path);
    validateRig(skin.rig, "fuzz: an imported skin");
    for (const Clip& clip : skin.clips) validateClip(clip, "fuzz: an imported clip");
  });
  attempt([&] {
    if (gltfAnimationNames(path).empty()) return;
    const MotionCapture motion = loadMotion(path);
    require(motion.frames > 0 && motion.turns.size() == motion.frames * motion.joints.size() &&
                motion.rootPositions.size() == motion.frames,
            "a loaded glTF motion's frames do not match its joints");
    for (const auto& q : motion.turns) require(q.coeffs().allFinite(), "a loaded glTF motion has a non-finite turn");
    for (const auto& p : motion.rootPositions) require(p.allFinite(), "a loaded glTF motion has a non-finite root position");
  });
  if (refused) std::rethrow_exception(refused);
}

/// Runs target `name` on `bytes`. Throws posemls::Error when the input is rejected.
inline void runTarget(const InputFolder& files, const std::string& name, std::string_view bytes) {
  if (name == "obj" || name == "ply" || name == "off" || name == "stl" || name == "gltf" || name == "glb")
    fuzzMesh(files, bytes, "." + name);
  else if (name == "ply_binary")
    fuzzMesh(files, plyBinaryFile(bytes), ".ply");
  else if (name == "gltf_scene")
    fuzzGltfScene(files, bytes);
  else if (name == "rig")
    fuzzRig(bytes);
  else if (name == "pose")
    fuzzPose(bytes);
  else if (name == "project")
    fuzzProject(files, bytes);
  else
    throw std::invalid_argument("no fuzz target '" + name + "'");
}

}  // namespace posemls::fuzz
