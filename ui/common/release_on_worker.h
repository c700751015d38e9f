#pragma once
// Drops a reference on a pool thread, so that freeing a big object (a deformer's weights:
// hundreds of MB at a million vertices) does not stall the GUI thread's event loop.

#include <QThreadPool>
#include <memory>
#include <utility>

namespace posemls::ui {

template <class T>
void releaseOnWorker(std::shared_ptr<T> object) {
  if (!object) return;
  QThreadPool::globalInstance()->start([object = std::move(object)]() mutable { object.reset(); });
}

}  // namespace posemls::ui
