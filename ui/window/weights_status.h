#pragma once
// The status bar's weights indicator: while the weights are recomputed on the worker
// thread, "weights" with a progress bar and a cancel button; hidden otherwise.

#include <QWidget>

class QLabel;
class QProgressBar;
class QToolButton;

namespace posemls::ui {

class Document;

class WeightsStatus : public QWidget {
  Q_OBJECT

 public:
  explicit WeightsStatus(Document& document, QWidget* parent = nullptr);

  QProgressBar* progressBar() const { return bar_; }
  QToolButton* cancelButton() const { return cancel_; }

 private slots:
  void started();
  void progressed(double fraction);
  void finished(bool ok, const QString& message);

 private:
  Document& document_;
  QLabel* label_;
  QProgressBar* bar_;
  QToolButton* cancel_;
};

}  // namespace posemls::ui
