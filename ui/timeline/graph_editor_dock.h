#pragma once
// The graph editor dock: the curve area (GraphEditorWidget) under a bar choosing the shown
// channels and the rotation order, setting the selected keys' interpolation and handle
// type, and framing all or the selection. It edits the clip through the same ClipEditor
// as the timeline's dope sheet, so both show and undo the same keys.

#include <QDockWidget>

class QComboBox;

namespace posemls::ui {

class ClipEditor;
class GraphEditorWidget;

class GraphEditorDock : public QDockWidget {
  Q_OBJECT

 public:
  explicit GraphEditorDock(QWidget* parent = nullptr);

  GraphEditorWidget* graph() const { return graph_; }
  QComboBox* channelsBox() const { return channels_; }
  QComboBox* orderBox() const { return order_; }
  QComboBox* interpolationBox() const { return interpolation_; }
  QComboBox* handleTypeBox() const { return handleType_; }

 private:
  void showSelection();

  GraphEditorWidget* graph_ = nullptr;
  QComboBox* channels_ = nullptr;
  QComboBox* order_ = nullptr;
  QComboBox* interpolation_ = nullptr;
  QComboBox* handleType_ = nullptr;
};

}  // namespace posemls::ui
