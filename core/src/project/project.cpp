#include "posemls/project/project.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>

#include "animation/animation_json.h"
#include "base/json_fields.h"
#include "posemls/animation/pose_evaluation.h"
#include "posemls/base/atomic_file.h"
#include "posemls/base/errors.h"
#include "posemls/base/input_file.h"
#include "posemls/figure/figure.h"
#include "posemls/mesh/mesh_io.h"
#include "posemls/project/mesh_frame.h"
#include "posemls/project/project_save.h"
#include "posemls/rig/rig_fit.h"
#include "posemls/rig/rig_ops.h"
#include "rig/rig_json.h"

namespace posemls {

namespace {

using json_fields::json;
constexpr int kProjectVersion = 1;

std::string projectLabel(const std::filesystem::path& path) { return "project '" + path.filename().string() + "'"; }

json meshToJson(const MeshSource& m) {
  if (m.builtinFigure) {
    json figure = {{"builtin", "figure"}, {"resolution", m.figureResolution}};
    if (m.upAxis != UpAxis::PosY) figure["up"] = upAxisName(m.upAxis);
    if (m.flipWinding) figure["flipWinding"] = true;
    return figure;
  }
  return {{"path", m.path},
          {"hash", m.contentHash},
          {"vertices", m.vertexCount},
          {"up", upAxisName(m.upAxis)},
          {"flipWinding", m.flipWinding}};
}

/// The optional "up" and "flipWinding" fields of a mesh block (mesh_frame.h).
void readFrame(const json& j, MeshSource& m, const std::string& where) {
  if (j.contains("up")) {
    const std::string up = json_fields::stringField<ProjectError>(j, "up", where + ": field 'mesh'");
    const auto axis = parseUpAxis(up);
    if (!axis) throw ProjectError(where + ": field 'mesh.up': expected +x, -x, +y, -y, +z or -z, got '" + up + "'");
    m.upAxis = *axis;
  }
  if (j.contains("flipWinding")) {
    if (!j["flipWinding"].is_boolean()) throw ProjectError(where + ": field 'mesh.flipWinding': expected true or false");
    m.flipWinding = j["flipWinding"].get<bool>();
  }
}

MeshSource meshFromJson(const json& j, const std::string& where) {
  MeshSource m;
  if (!j.is_object()) throw ProjectError(where + ": field 'mesh': expected an object");
  if (j.contains("builtin")) {
    if (j["builtin"] != "figure") throw ProjectError(where + ": field 'mesh.builtin': expected \"figure\"");
    m.builtinFigure = true;
    if (j.contains("resolution")) {
      const float r = json_fields::number<ProjectError>(j["resolution"], "mesh.resolution", where);
      if (r < 64 || r > 400) throw ProjectError(where + ": field 'mesh.resolution': expected 64 to 400");
      m.figureResolution = int(r);
    }
    readFrame(j, m, where);
    return m;
  }
  m.path = json_fields::stringField<ProjectError>(j, "path", where + ": field 'mesh'");
  if (m.path.empty()) throw ProjectError(where + ": field 'mesh.path': is empty");
  if (j.contains("hash")) m.contentHash = json_fields::stringField<ProjectError>(j, "hash", where + ": field 'mesh'");
  if (j.contains("vertices")) {
    // A whole number a mesh can have, read as a double (a float would round counts above
    // 2^24; converting a negative or huge value to size_t is undefined).
    const json& value = j["vertices"];
    const double count = value.is_number() ? value.get<double>() : -1.0;
    if (!(count >= 0 && count <= 4294967295.0 && count == std::floor(count)))
      throw ProjectError(where + ": field 'mesh.vertices': expected a whole number of vertices, 0 to 4294967295");
    m.vertexCount = std::size_t(count);
  }
  readFrame(j, m, where);
  return m;
}

json deformationToJson(const DeformOptions& d) {
  return {{"mode", modeName(d.mode)},     {"distance", distanceName(d.weights.distance)}, {"alpha", d.weights.alpha},
          {"frameWeight", d.frameWeight}, {"falloff", falloffName(d.weights.falloff)},    {"band", d.weights.band},
          {"reach", d.weights.reach},     {"cutoff", d.weights.cutoff}};
}

/// The `deformation` block over `d` (the fields it leaves out keep their values).
DeformOptions deformationFromJson(const json& j, DeformOptions d, const std::string& where) {
  if (!j.is_object()) throw ProjectError(where + ": field 'deformation': expected an object");
  try {
    if (j.contains("mode")) d.mode = modeFromName(json_fields::stringField<ProjectError>(j, "mode", where + ": deformation"));
    if (j.contains("distance"))
      d.weights.distance = distanceFromName(json_fields::stringField<ProjectError>(j, "distance", where + ": deformation"));
    // A block without one starts from the old defaults (loadProject, rigs/SCHEMA.md).
    if (j.contains("falloff"))
      d.weights.falloff = falloffFromName(json_fields::stringField<ProjectError>(j, "falloff", where + ": deformation"));
  } catch (const SolveError& e) {
    throw ProjectError(where + ": field 'deformation': " + e.what());
  }
  if (j.contains("alpha")) d.weights.alpha = json_fields::number<ProjectError>(j["alpha"], "deformation.alpha", where);
  if (d.weights.alpha < 0) throw ProjectError(where + ": field 'deformation.alpha': must be >= 0");
  if (j.contains("frameWeight"))
    d.frameWeight = json_fields::number<ProjectError>(j["frameWeight"], "deformation.frameWeight", where);
  if (d.frameWeight < 0) throw ProjectError(where + ": field 'deformation.frameWeight': must be >= 0");
  if (j.contains("band")) d.weights.band = json_fields::number<ProjectError>(j["band"], "deformation.band", where);
  if (!(d.weights.band > 0)) throw ProjectError(where + ": field 'deformation.band': must be > 0");
  if (j.contains("reach")) d.weights.reach = json_fields::number<ProjectError>(j["reach"], "deformation.reach", where);
  if (!(d.weights.reach >= 0)) throw ProjectError(where + ": field 'deformation.reach': must be >= 0");
  if (j.contains("cutoff")) d.weights.cutoff = json_fields::number<ProjectError>(j["cutoff"], "deformation.cutoff", where);
  if (!(d.weights.cutoff >= 0 && d.weights.cutoff < 0.5f))
    throw ProjectError(where + ": field 'deformation.cutoff': must be >= 0 and < 0.5");
  return d;
}

json viewToJson(const ViewSettings& v) {
  return {{"yaw", v.yawDegrees},          {"pitch", v.pitchDegrees},
          {"distance", v.distance},       {"target", json_fields::toJson(v.target)},
          {"showHandles", v.showHandles}, {"wireframe", v.wireframe},
          {"influence", v.influence},     {"onionSkin", v.onionSkin},
          {"onionFrames", v.onionFrames}, {"onionStep", v.onionStep}};
}

ViewSettings viewFromJson(const json& j, const std::string& where) {
  ViewSettings v;
  if (!j.is_object()) throw ProjectError(where + ": field 'view': expected an object");
  const std::string at = where + ": view";
  if (j.contains("yaw")) v.yawDegrees = json_fields::number<ProjectError>(j["yaw"], "yaw", at);
  if (j.contains("pitch")) v.pitchDegrees = json_fields::number<ProjectError>(j["pitch"], "pitch", at);
  if (j.contains("distance")) v.distance = json_fields::number<ProjectError>(j["distance"], "distance", at);
  if (j.contains("target")) v.target = json_fields::vector<ProjectError, 3>(j["target"], "target", at);
  auto flag = [&](const char* key, bool& out) {
    if (!j.contains(key)) return;
    if (!j[key].is_boolean()) throw ProjectError(at + ": field '" + key + "': expected true or false");
    out = j[key].get<bool>();
  };
  flag("showHandles", v.showHandles);
  flag("wireframe", v.wireframe);
  flag("influence", v.influence);
  flag("onionSkin", v.onionSkin);
  auto count = [&](const char* key, int& out, int most) {
    if (!j.contains(key)) return;
    if (!j[key].is_number_integer() || j[key].get<long long>() < 1 || j[key].get<long long>() > most) {
      throw ProjectError(at + ": field '" + key + "': expected a whole number from 1 to " + std::to_string(most));
    }
    out = j[key].get<int>();
  };
  count("onionFrames", v.onionFrames, ViewSettings::kMaxOnionFrames);
  count("onionStep", v.onionStep, ViewSettings::kMaxOnionStep);
  return v;
}

}  // namespace

std::string fileContentHash(const std::filesystem::path& path) {
  // Through the input gate first: a FIFO or /dev/zero as the project's mesh is refused, not hashed forever.
  withErrorType<ProjectError>(
      [&] { (void)InputFile(path, "mesh '" + path.string() + "'", std::numeric_limits<std::uintmax_t>::max()); });
  return withErrorType<ProjectError>([&] { return currentContentHash(path); });
}

Project newProject(const Rig& rig) {
  Project p;
  p.rig = rig;
  p.deformation.weights = weightOptionsFor(rig, p.deformation.weights);
  p.clips.push_back(Clip{});
  p.clips.back().name = "action";
  return p;
}

Project newProject(const std::filesystem::path& meshPath, const Rig& rig, const std::filesystem::path& projectPath,
                   std::optional<UpAxis> up, std::optional<bool> flip) {
  Project p = newProject(rig);
  const Mesh mesh = loadMesh(meshPath);  // validates it now rather than at the first open
  const auto folder = std::filesystem::absolute(projectPath).parent_path();
  p.mesh.path = std::filesystem::absolute(meshPath).lexically_relative(folder).generic_string();
  if (p.mesh.path.empty()) p.mesh.path = std::filesystem::absolute(meshPath).generic_string();
  p.mesh.contentHash = fileContentHash(meshPath);
  p.mesh.vertexCount = mesh.vertexCount();
  const MeshFrame detected = up && flip ? MeshFrame{} : detectMeshFrame(mesh);
  p.mesh.upAxis = up.value_or(detected.upAxis);
  p.mesh.flipWinding = flip.value_or(detected.flipWinding);
  rotateRig(p.rig, workingFrameRotation(p.mesh));
  return p;
}

namespace {

/// A project from its parsed document; `where` starts every message.
Project projectFromJson(const json& doc, const std::string& where) {
  json_fields::checkFormat<ProjectError>(doc, "posemls-project", kProjectVersion, where);
  Project p;
  if (!doc.contains("mesh")) throw ProjectError(where + ": missing field 'mesh'");
  p.mesh = meshFromJson(doc["mesh"], where);
  if (!doc.contains("rig")) throw ProjectError(where + ": missing field 'rig'");
  try {
    p.rig = rigFromJson(doc["rig"], where + ": rig");
  } catch (const RigError& e) {
    throw ProjectError(e.what());
  }
  // A project saved before the surface falloff (no `falloff` in its block, or no block)
  // opens with the settings of its time, not today's defaults.
  if (!doc.contains("deformation") || !doc["deformation"].is_object() || !doc["deformation"].contains("falloff"))
    p.deformation = deformOptionsBeforeSurfaceFalloff();
  // One saved before the point pairs' reach (none in its block) keeps the paper's pairs.
  else if (!doc["deformation"].contains("reach"))
    p.deformation.weights.reach = 0.0f;
  // The project's block wins; a project without one starts from the rig's settings.
  p.deformation.weights = weightOptionsFor(p.rig, p.deformation.weights);
  if (doc.contains("deformation")) p.deformation = deformationFromJson(doc["deformation"], p.deformation, where);
  if (!doc.contains("clips") || !doc["clips"].is_array() || doc["clips"].empty())
    throw ProjectError(where + ": field 'clips': expected a non-empty array");
  for (const json& c : doc["clips"]) p.clips.push_back(clipFromJson(c, where));
  if (doc.contains("activeClip")) {
    const float active = json_fields::number<ProjectError>(doc["activeClip"], "activeClip", where);
    if (active < 0 || active >= float(p.clips.size()) || active != std::floor(active))
      throw ProjectError(where + ": field 'activeClip': expected a clip index below " + std::to_string(p.clips.size()));
    p.activeClip = int(active);
  }
  if (doc.contains("currentFrame"))
    p.currentFrame = json_fields::number<ProjectError>(doc["currentFrame"], "currentFrame", where);
  if (doc.contains("view")) p.view = viewFromJson(doc["view"], where);
  return p;
}

}  // namespace

Project loadProject(const std::filesystem::path& path) {
  const std::string where = projectLabel(path);
  return projectFromJson(json_fields::parseFile<ProjectError>(path, where), where);
}

namespace {

void writeProject(const Project& project, const std::filesystem::path& path, const std::optional<std::string>& readHash) {
  json clips = json::array();
  for (const Clip& c : project.clips) clips.push_back(clipToJson(c));
  const json doc = {{"format", "posemls-project"},
                    {"version", kProjectVersion},
                    {"mesh", meshToJson(project.mesh)},
                    {"rig", rigToJson(project.rig)},
                    {"deformation", deformationToJson(project.deformation)},
                    {"clips", clips},
                    {"activeClip", project.activeClip},
                    {"currentFrame", project.currentFrame},
                    {"view", viewToJson(project.view)}};
  const std::string text = doc.dump(1) + "\n";
  // What is written must open again (issue 37): within the size loading allows, and read
  // back by the same reader; else the old file stays.
  const std::string refused = "cannot write '" + path.string() + "': ";
  if (text.size() > kMaxJsonFileBytes)
    throw ProjectError(refused + "the project would be " + std::to_string(text.size()) + " bytes, more than the limit of " +
                       std::to_string(kMaxJsonFileBytes) + " bytes a project may have to open again; nothing was written");
  try {
    (void)projectFromJson(json::parse(text), projectLabel(path));
  } catch (const std::exception& e) {
    throw ProjectError(refused + "it would not open again (" + e.what() + "); nothing was written");
  }
  try {
    writeFileAtomically(path, text, readHash);
  } catch (const Error& e) {
    throw ProjectError(e.what());
  }
}

}  // namespace

void saveProject(const Project& project, const std::filesystem::path& path) { writeProject(project, path, std::nullopt); }

void saveProjectUnlessChanged(const Project& project, const std::filesystem::path& path, const std::string& readHash) {
  writeProject(project, path, readHash);
}

Mesh loadProjectMesh(const Project& project, const std::filesystem::path& projectPath, bool acceptChanged) {
  if (project.mesh.builtinFigure) {
    FigureOptions options;
    options.resolution = project.mesh.figureResolution;
    Mesh figure = makeFigure(options);
    toWorkingFrame(figure, project.mesh);
    return figure;
  }
  std::filesystem::path meshPath = project.mesh.path;
  if (meshPath.is_relative()) meshPath = std::filesystem::absolute(projectPath).parent_path() / meshPath;
  const std::string where = projectLabel(projectPath) + ": mesh '" + project.mesh.path + "'";
  if (!std::filesystem::exists(meshPath)) throw ProjectError(where + ": file not found (looked for " + meshPath.string() + ")");
  if (!acceptChanged && !project.mesh.contentHash.empty()) {
    const std::string hash = fileContentHash(meshPath);
    if (hash != project.mesh.contentHash)
      throw ProjectError(where + ": the file changed since the project was saved (content hash " + hash + ", saved " +
                         project.mesh.contentHash + ")");
  }
  Mesh mesh = loadMesh(meshPath);
  if (project.mesh.vertexCount && mesh.vertexCount() != project.mesh.vertexCount && !acceptChanged)
    throw ProjectError(where + ": has " + std::to_string(mesh.vertexCount()) + " vertices, the project was made for " +
                       std::to_string(project.mesh.vertexCount));
  toWorkingFrame(mesh, project.mesh);
  return mesh;
}

}  // namespace posemls
