#pragma once
// The graph editor's curve area: the shown handles' channel curves, keys and Bezier
// handles, the current frame line. Click selects (Shift adds), dragging a key moves the
// selected keys (whole frames across, values up), dragging a handle sets its slope; each
// drag is one undo step through the ClipEditor the dope sheet uses too. Home frames all, F
// frames the selection, the wheel zooms (Ctrl: values only, Shift: frames only), the middle
// button pans.

#include <QStringList>
#include <QWidget>
#include <functional>
#include <optional>

#include "timeline/graph_editor_curves.h"
#include "timeline/graph_editor_view.h"

namespace posemls::ui {

class ClipEditor;

class GraphEditorWidget : public QWidget {
  Q_OBJECT

 public:
  explicit GraphEditorWidget(QWidget* parent = nullptr);

  /// The clip shown (not owned; nullptr: none). Call refresh() when it changes.
  void setClip(const Clip* clip);
  /// Where edits go (not owned; nullptr: read only).
  void setClipEditor(ClipEditor* editor);
  /// The handles whose curves are shown (the selected ones); empty: every track.
  void setHandleFilter(const QStringList& handles);
  QStringList handleFilter() const { return filter_; }
  void setRotationOrder(RotationOrder order);
  RotationOrder rotationOrder() const { return order_; }
  void setChannels(GraphChannels channels);
  /// The frame the current frame line is drawn at.
  void setCurrentFrame(double frame);
  double currentFrame() const { return currentFrame_; }

  const std::vector<GraphCurve>& curves() const { return curves_; }
  const std::vector<GraphPoint>& selection() const { return selection_; }
  const GraphEditorView& view() const { return view_; }
  /// Where `point` is drawn, if shown.
  std::optional<QPoint> pixelOf(const GraphPoint& point) const;

  /// Sets the interpolation / handle type of the selected keys, as one undo step.
  void setSelectedInterpolation(Interpolation interpolation);
  void setSelectedHandleType(KeyHandleType type);

 public slots:
  /// The clip changed: rebuild the curves (keeping the selection that still exists).
  void refresh();
  void frameAll();
  void frameSelected();

 signals:
  /// The selection changed (the dock shows its interpolation and handle type).
  void selectionChanged();
  /// An edit failed; `message` says why (the clip is unchanged).
  void editFailed(const QString& message);

 protected:
  void paintEvent(QPaintEvent* event) override;
  void resizeEvent(QResizeEvent* event) override;
  void mousePressEvent(QMouseEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;
  void mouseReleaseEvent(QMouseEvent* event) override;
  void wheelEvent(QWheelEvent* event) override;
  void keyPressEvent(QKeyEvent* event) override;

 private:
  void rebuild();
  void editSelected(const QString& undoText, const std::function<void(Clip&, const std::vector<KeyId>&)>& change);
  std::vector<KeyId> selectedKeyIds() const;
  void endDrag(bool apply);

  const Clip* clip_ = nullptr;
  ClipEditor* editor_ = nullptr;
  QStringList filter_;
  RotationOrder order_ = RotationOrder::XYZ;
  GraphChannels channels_;
  double currentFrame_ = 0.0;
  std::vector<GraphCurve> curves_;
  std::vector<GraphPoint> selection_;
  GraphEditorView view_;
  bool framedOnce_ = false;

  // A drag: the point pressed, the clip and curves when it began, the edit it makes.
  enum class Drag { None, Keys, Handle, Pan };
  Drag drag_ = Drag::None;
  QPoint pressPos_;
  GraphPoint pressed_;
  Clip dragStartClip_;
  std::vector<GraphCurve> dragStartCurves_;
  std::optional<Clip> dragResult_;
  double dragFrameOffset_ = 0.0;
};

}  // namespace posemls::ui
