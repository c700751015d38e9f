#pragma once
// IK targets and pole points in the viewport: where they are, which one is under the
// cursor, and how they are drawn (a target as a square with a cross, a pole as a point
// with a line from the middle joint). Pole handles are ordinary handles and are not here.

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "document/document.h"
#include "viewport/camera.h"
#include "viewport/overlay_scene.h"

namespace posemls::ui {

/// One control: chain index into Rig::ikChains, target or pole point.
struct IkControlRef {
  int chain = -1;
  bool pole = false;
  friend bool operator==(const IkControlRef&, const IkControlRef&) = default;
};

struct IkMarker {
  IkControlRef ref;
  Eigen::Vector3f position = Eigen::Vector3f::Zero();  ///< world, at the current frame
};

/// Every chain's target and pole point as shown now (none while the rig is edited).
std::vector<IkMarker> ikMarkers(const Document& document);

/// The marker within `radius` pixels of `pixel` (the nearest), or nullopt.
std::optional<IkMarker> pickIkMarker(const std::vector<IkMarker>& markers, const OrbitCamera& camera,
                                     const Eigen::Vector2f& pixel, const Eigen::Vector2f& viewSize, float radius = 10.0f);

/// Draws the markers, `highlighted` brighter, each pole linked to its chain's middle joint.
void addIkMarkers(OverlayScene& scene, const Document& document, const std::vector<IkMarker>& markers, const OrbitCamera& camera,
                  float viewHeight, std::optional<IkControlRef> highlighted);

}  // namespace posemls::ui
