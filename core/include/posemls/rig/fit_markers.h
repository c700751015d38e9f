#pragma once
// Markers: points the user places on a character for the template fit, as the well-known
// web auto-riggers ask for them. A biped's: chin, wrist.L/R, elbow.L/R, knee.L/R, groin;
// a quadruped's: nose, forepaw.L/R, hindpaw.L/R, tail. Each names the joint or the tip it
// fixes (kMarkers); the fit puts that joint there (inside the limb) and lays the rest of
// its chain between the fixed points. A markers file (rigs/SCHEMA.md "Markers"):
//
//   {"format": "posemls-markers", "version": 1,
//    "markers": {"chin": [0, 1.55, 0.08], "wrist.L": [0.72, 1.38, 0], ...}}

#include <Eigen/Core>
#include <filesystem>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace posemls {

/// What a marker fixes: the head (`tail` false) or the tail of the handle `handle`, or the
/// extremity of a limb chain's end (`tip`: the chain ending in `handle`).
struct MarkerMeaning {
  std::string_view marker;
  std::string_view handle;
  bool tail = false;
  bool tip = false;
  std::string_view where;  ///< what to click, for the window's prompt
};

/// Every marker the fit knows, bipeds' then quadrupeds'.
extern const std::vector<MarkerMeaning> kMarkers;

/// The markers a template asks for: those whose handle it has, in kMarkers order.
std::vector<MarkerMeaning> markersFor(const struct Rig& templateRig);

struct FitMarkers {
  std::map<std::string, Eigen::Vector3f> points;  ///< marker name -> position (mesh units)
  bool empty() const { return points.empty(); }
};

/// Reads a markers file. Throws RigError naming the file: bad JSON, an unknown marker
/// name (the known ones listed), a position that is not three finite numbers.
FitMarkers loadMarkers(const std::filesystem::path& path);
/// Writes a markers file atomically.
void saveMarkers(const FitMarkers& markers, const std::filesystem::path& path);

}  // namespace posemls
