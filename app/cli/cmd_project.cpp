// Project commands for scripts: new-project, key, clip and sample.
//
//   posemls-cli new-project MESH --rig RIG.json|skin -o PROJECT [--up auto|+y|+z|...] [--flip auto|yes|no]
//                                                               (MESH may be "figure")
//   posemls-cli key PROJECT --handle NAME --frame F [--rotate-deg X Y Z] [--translate X Y Z]
//                   [--scale S | --scale-along-across A B] [--interpolation constant|linear|bezier] [--delete]
//                   NAME may be an IK chain (its target), CHAIN.pole or CHAIN.blend; for those also
//                   [--at X Y Z] (a position instead of an offset) and [--blend W] (CHAIN)
//   posemls-cli clip PROJECT [--fps F] [--start F] [--end F] [--loop on|off] [--current-frame F] [--bake-ik]
//   posemls-cli sample PROJECT (--time SECONDS | --frame N) [--clip NAME] -o OUT.(obj|ply)

#include <iostream>
#include <sstream>

#include "cli_checks.h"
#include "commands.h"
#include "posemls/animation/animation.h"
#include "posemls/animation/pose_evaluation.h"
#include "posemls/base/atomic_file.h"
#include "posemls/mesh/mesh_io.h"
#include "posemls/project/project.h"
#include "posemls/project/project_save.h"
#include "posemls/rig/rig_fit.h"
#include "posemls/rig/rig_io.h"
#include "progress_printer.h"

namespace posemls::cli {

namespace {

Eigen::Vector3f vector3(const std::vector<std::string>& values, const std::string& option) {
  return {toFloat(values[0], option), toFloat(values[1], option), toFloat(values[2], option)};
}

// Rotation from Euler angles in degrees: about x, then y, then z, in the rig's rest axes.
Eigen::Quaternionf eulerDegrees(const Eigen::Vector3f& degrees) {
  const Eigen::Vector3f r = degrees * float(M_PI / 180.0);
  return Eigen::AngleAxisf(r.z(), Eigen::Vector3f::UnitZ()) * Eigen::AngleAxisf(r.y(), Eigen::Vector3f::UnitY()) *
         Eigen::AngleAxisf(r.x(), Eigen::Vector3f::UnitX());
}

std::size_t keyCount(const Clip& clip) {
  std::size_t count = 0;
  for (const auto& [name, track] : clip.tracks) count += track.translation.size() + track.rotation.size() + track.scale.size();
  return count;
}

bool onOff(const std::string& text, const std::string& option) {
  if (text == "on" || text == "true" || text == "1") return true;
  if (text == "off" || text == "false" || text == "0") return false;
  throw UsageError("option " + option + ": expected on or off, got '" + text + "'");
}

// What a key's NAME stands for besides a handle: an IK chain's target, pole or blend.
struct IkControlName {
  const IkChain* chain = nullptr;
  enum Part { Target, Pole, Blend } part = Target;
};

IkControlName ikControlNamed(const Rig& rig, const std::string& name) {
  for (const IkChain& chain : rig.ikChains) {
    if (name == chain.name) return {&chain, IkControlName::Target};
    if (name == ikPoleTrack(chain) && chain.poleHandle.empty()) return {&chain, IkControlName::Pole};
    if (name == ikBlendTrack(chain)) return {&chain, IkControlName::Blend};
  }
  return {};
}

/// The project's clip called `name`; a UsageError listing the clips otherwise.
const Clip& namedClip(const Project& project, const std::string& name) {
  std::string names;
  for (const Clip& clip : project.clips) {
    if (clip.name == name) return clip;
    names += (names.empty() ? "'" : ", '") + clip.name + "'";
  }
  throw UsageError("option --clip: no clip '" + name + "' in the project (its clips: " + names + ")");
}

}  // namespace

int runNewProject(Args& args) {
  const std::string rigPath = args.required("--rig");
  const std::string outPath = args.required("-o");
  const std::optional<std::string> upText = args.option("--up");
  const std::optional<std::string> flipText = args.option("--flip");
  const std::string meshPath = args.positional("MESH (a mesh file, or 'figure' for the bundled figure)");
  args.finish();
  // --up and --flip: "auto" (the default) detects the up axis and flips an inside-out mesh.
  std::optional<UpAxis> up;
  if (upText && *upText != "auto") {
    up = parseUpAxis(*upText);
    if (!up) throw UsageError("option --up: expected auto, +x, -x, +y, -y, +z or -z, got '" + *upText + "'");
  }
  std::optional<bool> flip;
  if (flipText && *flipText != "auto") {
    if (*flipText != "yes" && *flipText != "no")
      throw UsageError("option --flip: expected auto, yes or no, got '" + *flipText + "'");
    flip = *flipText == "yes";
  }
  if (rigPath == "skin") {
    if (meshPath == "figure") throw UsageError("--rig skin reads a rigged .gltf or .glb file, not the bundled figure");
    std::vector<std::string> notes;
    const Project project = newProjectFromSkin(meshPath, outPath, up, flip, &notes);
    saveProject(project, outPath);
    std::cout << "wrote " << outPath << ": mesh " << project.mesh.path << ", rig '" << project.rig.name << "' from its skin: "
              << project.rig.handles.size() << " bones\n";
    for (const Clip& clip : project.clips)
      std::cout << "  clip '" << clip.name << "': frames " << clip.startFrame << " to " << clip.endFrame << " at " << clip.fps << " fps, "
                << clip.tracks.size() << " tracks\n";
    for (const std::string& note : notes) std::cout << "  note: " << note << "\n";
    std::cout << "  mesh up axis " << upAxisName(project.mesh.upAxis) << (up ? " (given)" : " (detected)") << "\n";
    return 0;
  }
  const Rig rig = loadRig(rigPath);
  Project project = meshPath == "figure" ? newProject(rig) : newProject(meshPath, rig, outPath, up, flip);
  if (meshPath == "figure") {
    project.mesh.builtinFigure = true;
    if (up) {
      project.mesh.upAxis = *up;
      rotateRig(project.rig, rotationToYUp(*up));
    }
    project.mesh.flipWinding = flip.value_or(false);
  }
  saveProject(project, outPath);
  std::cout << "wrote " << outPath << ": mesh " << (project.mesh.builtinFigure ? "(bundled figure)" : project.mesh.path)
            << ", rig '" << rig.name << "' with " << rig.handles.size() << " handles\n"
            << "  mesh up axis " << upAxisName(project.mesh.upAxis) << (up ? " (given)" : " (detected)")
            << (project.mesh.flipWinding ? "; faces flipped (the file is wound inside-out)" : "") << "\n";
  return 0;
}

int runKey(Args& args) {
  const std::string handle = args.required("--handle");
  const double frame = frameNumber(args.required("--frame"), "--frame");
  const auto rotate = args.values("--rotate-deg", 3);
  const auto translate = args.values("--translate", 3);
  const auto scale = args.option("--scale");
  const auto scale2 = args.values("--scale-along-across", 2);
  const auto interpolationText = args.option("--interpolation");
  const auto at = args.values("--at", 3);
  const auto blend = args.option("--blend");
  const bool remove = args.flag("--delete");
  const std::string projectPath = args.positional("PROJECT");
  args.finish();

  Interpolation interpolation = Interpolation::Bezier;
  if (interpolationText) {
    const auto parsed = interpolationFromName(*interpolationText);
    if (!parsed)
      throw UsageError("option --interpolation: expected constant, linear or bezier, got '" + *interpolationText + "'");
    interpolation = *parsed;
  }
  const std::string readHash = currentContentHash(projectPath);  // a concurrent writer's edit is not lost
  Project project = loadProject(projectPath);
  const IkControlName control = ikControlNamed(project.rig, handle);
  if (project.rig.find(handle) < 0 && !control.chain)
    throw ProjectError("project '" + projectPath + "': handle '" + handle + "' is not in the rig '" + project.rig.name +
                       "' (nor an IK chain's target, pole or blend)");
  if ((at || blend) && !control.chain) throw UsageError("--at and --blend key an IK chain's target, pole or blend, not a handle");
  if (control.chain && (scale || scale2 || (rotate && control.part != IkControlName::Target)))
    throw UsageError("an IK " + std::string(control.part == IkControlName::Target ? "target" : "pole or blend") +
                     " is keyed with " +
                     (control.part == IkControlName::Target ? "--translate, --at or --rotate-deg" : "--translate or --at") +
                     (control.part == IkControlName::Target ? " (and its chain's blend with --blend)" : ""));
  Clip& clip = project.clip();
  std::ostringstream done;
  if (control.chain && !remove) {
    const IkChain& chain = *control.chain;
    if (blend && control.part == IkControlName::Pole)
      throw UsageError("--blend goes with the chain's name, '" + chain.name + "'");
    const bool pole = control.part == IkControlName::Pole;
    const Eigen::Vector3f rest = pole ? chain.pole : chain.target;
    if (at && translate) throw UsageError("give --at or --translate, not both");
    if (!at && !translate && !rotate && !blend) throw UsageError("give --at, --translate, --rotate-deg or --blend (or --delete)");
    const std::string track = control.part == IkControlName::Blend ? ikBlendTrack(chain) : pole ? ikPoleTrack(chain) : chain.name;
    if (control.part == IkControlName::Blend) {
      if (at || rotate) throw UsageError("key a blend with --blend W");
      if (translate) insertKey(clip, track, TranslationKey{frame, vector3(*translate, "--translate"), interpolation});
    } else {
      if (at) insertKey(clip, track, TranslationKey{frame, vector3(*at, "--at") - rest, interpolation});
      if (translate) insertKey(clip, track, TranslationKey{frame, vector3(*translate, "--translate"), interpolation});
      if (rotate) insertKey(clip, track, RotationKey{frame, eulerDegrees(vector3(*rotate, "--rotate-deg")), interpolation});
    }
    if (blend) {
      const double w = toNumber(*blend, "--blend");
      if (!(w >= 0.0 && w <= 1.0)) throw UsageError("option --blend: expected a number in [0, 1], got '" + *blend + "'");
      insertKey(clip, ikBlendTrack(chain), TranslationKey{frame, {float(w), 0.0f, 0.0f}, interpolation});
    }
    done << "keyed IK '" << handle << "' at frame " << frame << " (" << interpolationName(interpolation) << ")\n";
  } else if (remove) {
    std::vector<KeyId> keys;
    for (Channel c : {Channel::Translation, Channel::Rotation, Channel::Scale}) keys.push_back({handle, c, frame});
    done << "deleted " << deleteKeys(clip, keys) << " keys of '" << handle << "' at frame " << frame << "\n";
  } else {
    if (!rotate && !translate && !scale && !scale2)
      throw UsageError("give --rotate-deg, --translate, --scale or --scale-along-across (or --delete)");
    if (rotate) insertKey(clip, handle, RotationKey{frame, eulerDegrees(vector3(*rotate, "--rotate-deg")), interpolation});
    if (translate) insertKey(clip, handle, TranslationKey{frame, vector3(*translate, "--translate"), interpolation});
    if (scale)
      insertKey(clip, handle, ScaleKey{frame, Eigen::Vector2f::Constant(toFloat(*scale, "--scale")), interpolation});
    if (scale2)
      insertKey(
          clip, handle,
          ScaleKey{frame,
                   {toFloat((*scale2)[0], "--scale-along-across"), toFloat((*scale2)[1], "--scale-along-across")},
                   interpolation});
    done << "keyed '" << handle << "' at frame " << frame << " (" << interpolationName(interpolation) << ")\n";
  }
  saveProjectUnlessChanged(project, projectPath, readHash);
  std::cout << done.str();  // said once it is saved: a refused save prints no "keyed"
  return 0;
}

int runClip(Args& args) {
  const auto fps = args.option("--fps");
  const auto start = args.option("--start");
  const auto end = args.option("--end");
  const auto loop = args.option("--loop");
  const auto current = args.option("--current-frame");
  const bool bakeIk = args.flag("--bake-ik");
  const std::string projectPath = args.positional("PROJECT");
  args.finish();
  std::optional<std::size_t> baked;
  const std::string readHash = currentContentHash(projectPath);
  Project project = loadProject(projectPath);
  Clip& clip = project.clip();
  if (bakeIk) {
    if (project.rig.ikChains.empty()) throw ProjectError("project '" + projectPath + "': the rig has no IK chains to bake");
    baked = bakeIkToFk(clip, project.rig);
  }
  if (fps) {
    // Retiming keeps each key's time; a rate so low that keys fall on one frame would merge them.
    const std::size_t before = keyCount(clip);
    setClipFps(clip, fpsNumber(*fps), true);
    if (const std::size_t after = keyCount(clip); after != before)
      throw UsageError("option --fps: at " + *fps + " fps keys would fall on the same frame and merge (" +
                       std::to_string(before) + " keys would become " + std::to_string(after) + "); nothing was written");
  }
  if (start) clip.startFrame = frameNumber(*start, "--start");
  if (end) clip.endFrame = frameNumber(*end, "--end");
  if (loop) clip.loop = onOff(*loop, "--loop");
  if (current) project.currentFrame = frameNumber(*current, "--current-frame");
  validateClip(clip, "project '" + projectPath + "': clip '" + clip.name + "'");
  saveProjectUnlessChanged(project, projectPath, readHash);
  if (baked) std::cout << "baked IK into " << *baked << " keys\n";
  std::cout << "clip '" << clip.name << "': frames " << clip.startFrame << " to " << clip.endFrame << " at " << clip.fps
            << " fps (" << clip.duration() << " s)" << (clip.loop ? ", looping" : "") << "\n";
  return 0;
}

int runSample(Args& args) {
  const auto time = args.option("--time");
  const auto frameText = args.option("--frame");
  const auto clipName = args.option("--clip");
  const std::string outPath = args.required("-o");
  const std::string projectPath = args.positional("PROJECT");
  args.finish();
  if (bool(time) == bool(frameText)) throw UsageError("give exactly one of --time SECONDS and --frame N");

  const Project project = loadProject(projectPath);
  const Clip& clip = clipName ? namedClip(project, *clipName) : project.clip();
  const double frame = time ? clip.startFrame + toNumber(*time, "--time") * clip.fps : frameNumber(*frameText, "--frame");
  refuseProjectInput(outPath, project, projectPath);
  Mesh mesh = loadProjectMesh(project, projectPath);
  ProgressPrinter progress("weights");
  const Deformer deformer(mesh, project.rig.deformationHandles(), project.deformation, progress.callback());
  progress.done();
  std::vector<Eigen::Vector3f> posed(mesh.vertexCount());
  evaluateFrame(deformer, project.rig, clip, frame, posed);
  mesh.positions = std::move(posed);
  std::vector<Eigen::Vector3f> normals;
  computeVertexNormals(mesh.positions, mesh.triangles, normals);
  saveMesh(mesh, outPath, &normals);
  std::cout << "sampled clip '" << clip.name << "' at frame " << frame << " (" << (frame - clip.startFrame) / clip.fps
            << " s): " << mesh.vertexCount() << " vertices -> " << outPath << "\n";
  return 0;
}

}  // namespace posemls::cli
