#pragma once
// Building and adjusting the rig in the viewport (the mesh and handles shown at rest):
//  - Edit: click a handle to select it; drag a joint (a head or tail dot) to move it, and
//    the joints glued to it (a bone's tail and its children's heads) with it; G moves the
//    active joint modally (Enter or click confirms, Esc or right click cancels); Ctrl+wheel
//    over a handle changes its radius (the plain wheel zooms, as in every mode).
//  - Add bone: each click casts a ray and puts a joint midway between where it enters the
//    mesh and where it leaves; from the second click on, each click adds a bone from the
//    last joint, the child of the previous one (the first, of the active handle). Esc ends
//    the chain; Esc again goes back to Edit.
//  - Add point: each click on the surface adds a point handle there (a child of the active
//    handle, if any).
// Every change is one undo step (a drag or a run of wheel steps merges into one).

#include <Eigen/Core>
#include <functional>
#include <optional>
#include <vector>

#include "document/document.h"
#include "tools/viewport_tool.h"
#include "viewport/picking.h"

namespace posemls::ui {

class Viewport;

class RigTool : public ViewportTool {
 public:
  enum class Mode { Edit, AddBone, AddPoint };

  RigTool(Viewport& viewport, Document& document);

  Mode mode() const { return mode_; }
  /// Switches mode (ending a chain or a drag) and tells the listener.
  void setMode(Mode mode);
  /// Called after every mode change, Esc's included (the actions' checked state follows it).
  void setModeListener(std::function<void()> listener) { modeListener_ = std::move(listener); }
  /// Ends the bone chain being placed (the joints placed stay).
  void endChain();
  /// The joint the next bone starts from while placing a chain.
  std::optional<Eigen::Vector3f> chainJoint() const { return chainJoint_; }

  bool mousePress(QMouseEvent* event) override;
  bool mouseMove(QMouseEvent* event) override;
  bool mouseRelease(QMouseEvent* event) override;
  bool keyPress(QKeyEvent* event) override;
  bool wheel(QWheelEvent* event) override;
  void decorate(OverlayScene& scene, HandleHighlight& highlight) const override;
  bool busy() const override { return dragging_; }
  void cancel(bool restore = true) override;

 private:
  void placeBoneJoint(const Eigen::Vector2f& pixel, Qt::KeyboardModifiers modifiers);
  void placePoint(const Eigen::Vector2f& pixel);
  void beginJointDrag(const JointRef& joint, const Eigen::Vector2f& pixel, bool modal);
  void dragTo(const Eigen::Vector2f& pixel);
  void finishDrag();
  float meshScale() const;

  Viewport& viewport_;
  Document& document_;
  Mode mode_ = Mode::Edit;

  // Add bone
  std::optional<Eigen::Vector3f> chainJoint_;
  float chainRadius_ = 0.0f;  ///< half chord at the chain joint
  int chainParent_ = -1;

  // Joint drags
  bool dragging_ = false;
  bool modal_ = false;
  std::vector<JointRef> dragJoints_;
  Eigen::Vector3f dragStart_ = Eigen::Vector3f::Zero();
  Eigen::Vector2f dragPixel_ = Eigen::Vector2f::Zero();
  std::optional<RigState> before_;
  JointRef activeJoint_;
  int hovered_ = -1;
  std::optional<JointRef> hoveredJoint_;
  Eigen::Vector2f lastPixel_ = Eigen::Vector2f::Zero();
  int wheelSerial_ = 0;  ///< merge key of the current run of wheel steps
  std::function<void()> modeListener_;
};

}  // namespace posemls::ui
