#include "timeline/timeline_dock.h"

#include <QAction>
#include <QComboBox>

#include "common/arrow_keys.h"
#include <QDoubleSpinBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QSignalBlocker>
#include <QToolButton>
#include <QVBoxLayout>
#include <exception>
#include <functional>

#include "timeline/clip_editor.h"
#include "timeline/playback_controller.h"
#include "timeline/timeline_widget.h"

namespace posemls::ui {

namespace {

QDoubleSpinBox* makeSpinBox(const QString& name, double minimum, double maximum, int decimals, QWidget* parent) {
  auto* box = new QDoubleSpinBox(parent);
  box->setObjectName(name);
  box->setRange(minimum, maximum);
  box->setDecimals(decimals);
  box->setKeyboardTracking(false);  // one edit on Enter or focus out, not one per digit
  box->setAccelerated(true);
  return box;
}

QToolButton* makeButton(QAction* action, QWidget* parent) {
  auto* button = new QToolButton(parent);
  button->setDefaultAction(action);
  button->setAutoRaise(true);
  return button;
}

}  // namespace

TimelineDock::TimelineDock(QWidget* parent) : QDockWidget(tr("Timeline"), parent) {
  setObjectName("timelineDock");
  playback_ = new PlaybackController(this);

  auto* content = new QWidget(this);
  auto* column = new QVBoxLayout(content);
  column->setContentsMargins(4, 2, 4, 4);
  column->setSpacing(2);
  auto* bar = new QHBoxLayout;
  column->addLayout(bar);

  for (QAction* action :
       {playback_->startAction(), playback_->previousKeyAction(), playback_->previousFrameAction(), playback_->playAction(),
        playback_->nextFrameAction(), playback_->nextKeyAction(), playback_->endAction()})
    bar->addWidget(makeButton(action, content));

  bar->addSpacing(8);
  clipBox_ = new QComboBox(content);
  clipBox_->setObjectName("clipBox");
  clipBox_->setToolTip(tr("The clip shown, played and edited (an imported file's animations, motion captures)"));
  clipBox_->setSizeAdjustPolicy(QComboBox::AdjustToMinimumContentsLengthWithIcon);
  clipBox_->setMinimumContentsLength(8);
  bar->addWidget(clipBox_);
  keepArrowKeys(clipBox_);
  connect(clipBox_, &QComboBox::activated, this, &TimelineDock::clipChosen);
  bar->addWidget(new QLabel(tr("Frame"), content));
  frameBox_ = makeSpinBox("currentFrame", -1e6, 1e6, 2, content);
  bar->addWidget(frameBox_);

  insertKeyAction_ = new QAction(tr("Insert key"), this);
  insertKeyAction_->setShortcut(QKeySequence(Qt::Key_I));
  insertKeyAction_->setToolTip(tr("Key the selected handles' translation, rotation and scale (I)"));
  autoKeyAction_ = new QAction(tr("Auto key"), this);
  autoKeyAction_->setCheckable(true);
  autoKeyAction_->setToolTip(tr("Key every pose change on the current frame"));
  bar->addSpacing(8);
  bar->addWidget(makeButton(insertKeyAction_, content));
  bar->addWidget(makeButton(autoKeyAction_, content));
  bar->addStretch(1);

  bar->addWidget(new QLabel(tr("Start"), content));
  startBox_ = makeSpinBox("startFrame", -1e6, 1e6, 0, content);
  bar->addWidget(startBox_);
  bar->addWidget(new QLabel(tr("End"), content));
  endBox_ = makeSpinBox("endFrame", -1e6, 1e6, 0, content);
  bar->addWidget(endBox_);
  bar->addWidget(new QLabel(tr("FPS"), content));
  fpsBox_ = makeSpinBox("fps", 0.001, 1000.0, 3, content);
  bar->addWidget(fpsBox_);
  loopButton_ = new QToolButton(content);
  loopButton_->setObjectName("loop");
  loopButton_->setText(tr("Loop"));
  loopButton_->setCheckable(true);
  loopButton_->setToolTip(tr("Loop playback over the range"));
  bar->addWidget(loopButton_);
  fpsLabel_ = new QLabel(content);
  fpsLabel_->setObjectName("achievedFps");
  fpsLabel_->setMinimumWidth(fpsLabel_->fontMetrics().horizontalAdvance("000.0 fps"));
  bar->addWidget(fpsLabel_);

  timeline_ = new TimelineWidget(content);
  column->addWidget(timeline_, 1);
  setWidget(content);

  connect(timeline_, &TimelineWidget::frameScrubbed, playback_, &PlaybackController::setCurrentFrame);
  connect(playback_, &PlaybackController::frameChanged, timeline_, &TimelineWidget::setCurrentFrame);
  connect(playback_, &PlaybackController::frameChanged, this, [this](double frame) {
    const QSignalBlocker blocker(frameBox_);
    frameBox_->setValue(frame);
  });
  connect(frameBox_, &QDoubleSpinBox::valueChanged, playback_, &PlaybackController::setCurrentFrame);
  connect(playback_, &PlaybackController::achievedFpsMeasured, this,
          [this](double fps) { fpsLabel_->setText(tr("%1 fps").arg(fps, 0, 'f', 1)); });
  connect(playback_, &PlaybackController::playingChanged, this, [this](bool playing) {
    if (!playing) fpsLabel_->clear();
  });
  connect(timeline_, &TimelineWidget::editFailed, this, &TimelineDock::editFailed);
  connect(playback_, &PlaybackController::playbackFailed, this, &TimelineDock::editFailed);

  connect(startBox_, &QDoubleSpinBox::valueChanged, this, [this](double start) {
    editClip(tr("Set start frame"), true, [start](Clip& clip) {
      clip.startFrame = start;
      if (clip.endFrame < start) clip.endFrame = start;
    });
  });
  connect(endBox_, &QDoubleSpinBox::valueChanged, this, [this](double end) {
    editClip(tr("Set end frame"), true, [end](Clip& clip) {
      clip.endFrame = end;
      if (clip.startFrame > end) clip.startFrame = end;
    });
  });
  connect(fpsBox_, &QDoubleSpinBox::valueChanged, this,
          [this](double fps) { editClip(tr("Set frame rate"), true, [fps](Clip& clip) { setClipFps(clip, fps, false); }); });
  connect(loopButton_, &QToolButton::toggled, this, [this](bool loop) {
    editClip(loop ? tr("Loop playback") : tr("Stop looping"), false, [loop](Clip& clip) { clip.loop = loop; });
  });
  refresh();
}

QList<QAction*> TimelineDock::shortcutActions() const { return playback_->actions() << insertKeyAction_ << autoKeyAction_; }

void TimelineDock::setClip(const Clip* clip) {
  clip_ = clip;
  timeline_->setClip(clip);
  playback_->setClip(clip);
  refresh();
}

void TimelineDock::setClipNames(const QStringList& names, int active) {
  const QSignalBlocker block(clipBox_);
  QStringList shown;
  for (int i = 0; i < clipBox_->count(); ++i) shown << clipBox_->itemText(i);
  if (shown != names) {
    clipBox_->clear();
    clipBox_->addItems(names);
  }
  clipBox_->setCurrentIndex(active);
}

void TimelineDock::setClipEditor(ClipEditor* editor) {
  editor_ = editor;
  timeline_->setClipEditor(editor);
  refresh();
}

void TimelineDock::setHandleFilter(const QStringList& handles) {
  timeline_->setHandleFilter(handles);
  playback_->setHandleFilter(handles);
}

void TimelineDock::refresh() {
  timeline_->refresh();
  playback_->refresh();
  const bool editable = clip_ && editor_;
  for (QWidget* w : {static_cast<QWidget*>(startBox_), static_cast<QWidget*>(endBox_), static_cast<QWidget*>(fpsBox_),
                     static_cast<QWidget*>(loopButton_)})
    w->setEnabled(editable);
  frameBox_->setEnabled(clip_ != nullptr);
  insertKeyAction_->setEnabled(editable);
  autoKeyAction_->setEnabled(editable);
  const QSignalBlocker b0(startBox_), b1(endBox_), b2(fpsBox_), b3(loopButton_), b4(frameBox_);
  if (clip_) {
    startBox_->setValue(clip_->startFrame);
    endBox_->setValue(clip_->endFrame);
    fpsBox_->setValue(clip_->fps);
    loopButton_->setChecked(clip_->loop);
  }
  frameBox_->setValue(playback_->currentFrame());
}

void TimelineDock::editClip(const QString& undoText, bool mergeable, const std::function<void(Clip&)>& change) {
  if (clip_ && editor_) {
    try {
      Clip after = *clip_;
      change(after);
      validateClip(after, {});
      editor_->applyClipEdit(after, undoText, mergeable);
    } catch (const std::exception& e) {
      emit editFailed(undoText + ": " + QString::fromUtf8(e.what()));
    }
  }
  refresh();  // also puts a refused value back in its box
}

}  // namespace posemls::ui
