#pragma once
// Posing in the viewport: click a handle to select it (Shift adds), drag a gizmo part
// (translate axes and planes, rotate rings and the view ring, scale axial, radial and
// uniform; local space has Y along the bone, as in Blender), or press G, R or S for
// Blender's modal transforms: X, Y or Z constrain (Shift: the plane) to the parent's
// axis, the same key again to the handle's own (R Y Y twists), a third time frees it;
// typed numbers set the amount, Enter or a click confirms, Esc or a right click cancels.
// Each confirmed transform is one undo step.

#include <Eigen/Core>
#include <QString>
#include <memory>
#include <optional>

#include "document/document.h"
#include "tools/ik_controls.h"
#include "tools/transform_math.h"
#include "tools/transform_session.h"
#include "tools/viewport_tool.h"
#include "viewport/gizmo.h"

namespace posemls::ui {

class Viewport;

class PoseTool : public ViewportTool {
 public:
  PoseTool(Viewport& viewport, Document& document);
  ~PoseTool() override;

  GizmoKind gizmoKind() const { return kind_; }
  void setGizmoKind(GizmoKind kind) { kind_ = kind; }
  TransformSpace space() const { return space_; }
  void setSpace(TransformSpace space) { space_ = space; }
  /// The gizmo of the active handle as drawn now, or nullopt (nothing selected).
  std::optional<GizmoFrame> gizmoFrame() const;

  /// Starts a modal transform of the selection at the cursor `pixel`. False without a selection.
  bool beginModal(GizmoKind kind, const Eigen::Vector2f& pixel);

  bool mousePress(QMouseEvent* event) override;
  bool mouseMove(QMouseEvent* event) override;
  bool mouseRelease(QMouseEvent* event) override;
  bool keyPress(QKeyEvent* event) override;
  void decorate(OverlayScene& scene, HandleHighlight& highlight) const override;
  bool busy() const override { return session_ != nullptr; }
  void cancel(bool restore = true) override;

 private:
  void begin(GizmoKind kind, const Eigen::Vector2f& pixel, GizmoPart part);
  void update(const Eigen::Vector2f& pixel);
  void confirm();
  void updateHover(const Eigen::Vector2f& pixel);
  void showStatus();
  bool dragIk(const Eigen::Vector2f& pixel);  ///< moves the dragged IK control; false without one

  Viewport& viewport_;
  Document& document_;
  GizmoKind kind_ = GizmoKind::Rotate;
  TransformSpace space_ = TransformSpace::Local;
  Eigen::Matrix3f keyAxes_[2];  // the X, Y, Z keys' frames: the parent's, then the handle's own
  std::unique_ptr<TransformSession> session_;
  bool modal_ = false;        ///< a G/R/S transform (confirmed by a click), not a gizmo drag
  bool interacting_ = false;  ///< the document was told an interaction began (display proxy)
  GizmoPart dragPart_ = GizmoPart::None;
  GizmoPart hoveredPart_ = GizmoPart::None;
  int hoveredHandle_ = -1;
  QString typed_;
  Eigen::Vector2f lastPixel_ = Eigen::Vector2f::Zero();
  std::optional<PoseState> before_;
  std::optional<IkControlRef> hoveredIk_;
  std::optional<IkControlRef> draggedIk_;             ///< an IK target or pole being dragged in the view plane
  Eigen::Vector3f ikGrab_ = Eigen::Vector3f::Zero();  ///< the control minus the grab point
  float ikDepth_ = 0.0f;                              ///< the grab point's distance along the view direction
  int ikDragCount_ = 0;                               ///< each drag its own merge key: one undo step per drag
};

}  // namespace posemls::ui
