// The GUI's workers (ui/common): BackgroundTask's one-at-a-time start, its restart where
// the latest request wins, cancel and abandon; runWithProgress serving events until the
// work ends and rethrowing its error; releaseOnWorker freeing off the GUI thread.

#include <gtest/gtest.h>

#include <QTest>
#include <QThread>
#include <QTimer>
#include <atomic>
#include <memory>
#include <stdexcept>
#include <thread>

#include "common/background_task.h"
#include "common/progress_wait.h"
#include "common/release_on_worker.h"
#include "posemls/base/errors.h"

namespace posemls::ui {
namespace {

/// Work that reports progress until `release` is set (or it is cancelled).
BackgroundTask::Work waitingWork(const std::shared_ptr<std::atomic<bool>>& release) {
  return [release](const ProgressCallback& progress) {
    while (!release->load()) {
      if (!progress(0.5)) throw Cancelled();
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  };
}

TEST(BackgroundTask, StartRunsOneAtATimeAndReportsTheEndOnItsOwnThread) {
  BackgroundTask task;
  auto release = std::make_shared<std::atomic<bool>>(false);
  QThread* doneOn = nullptr;
  QString error = "not called";
  ASSERT_TRUE(task.start(waitingWork(release), [&](const QString& e, bool) {
    error = e;
    doneOn = QThread::currentThread();
  }));
  EXPECT_TRUE(task.running());
  EXPECT_FALSE(task.start([](const ProgressCallback&) {}, [](const QString&, bool) {})) << "one at a time";
  release->store(true);
  ASSERT_TRUE(QTest::qWaitFor([&] { return !task.running(); }, 10000));
  EXPECT_TRUE(error.isEmpty());
  EXPECT_EQ(doneOn, QThread::currentThread()) << "the end is reported on the owner's thread";
}

TEST(BackgroundTask, RestartAbandonsTheRunningWorkAndOnlyTheLatestEnds) {
  BackgroundTask task;
  auto first = std::make_shared<std::atomic<bool>>(false), second = std::make_shared<std::atomic<bool>>(false);
  int firstDone = 0, secondDone = 0;
  task.restart(waitingWork(first), [&](const QString&, bool) { ++firstDone; });
  task.restart(waitingWork(second), [&](const QString&, bool) { ++secondDone; });
  first->store(true);
  second->store(true);
  ASSERT_TRUE(QTest::qWaitFor([&] { return !task.running(); }, 10000));
  QTest::qWait(20);  // a late report of the abandoned run would arrive now
  EXPECT_EQ(firstDone, 0) << "an abandoned run's end is never reported";
  EXPECT_EQ(secondDone, 1);
}

TEST(BackgroundTask, CancelReportsCancelledAndAbandonReportsNothing) {
  BackgroundTask task;
  auto never = std::make_shared<std::atomic<bool>>(false);
  bool cancelled = false;
  task.start(waitingWork(never), [&](const QString&, bool c) { cancelled = c; });
  task.cancel();
  ASSERT_TRUE(QTest::qWaitFor([&] { return !task.running(); }, 10000));
  EXPECT_TRUE(cancelled);

  int ended = 0;
  task.start(waitingWork(never), [&](const QString&, bool) { ++ended; });
  task.abandon();
  EXPECT_FALSE(task.running()) << "abandoned at once";
  QTest::qWait(20);
  EXPECT_EQ(ended, 0);
}

TEST(ProgressWait, ServesEventsUntilTheWorkEndsAndRethrowsItsError) {
  int served = 0;
  QTimer ticker;
  QObject::connect(&ticker, &QTimer::timeout, [&] { ++served; });
  ticker.start(1);
  std::atomic<int> steps{0};
  runWithProgress(nullptr, "work", [&](const ProgressCallback& progress) {
    // Runs until the GUI thread has served the timer: the wait goes on serving events.
    while (served < 5 && steps < 100000) {
      progress(0.5);
      ++steps;
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
  });
  EXPECT_GE(served, 5) << "the event loop ran during the wait";
  EXPECT_EQ(progressWaitsRunning(), 0);
  EXPECT_THROW(runWithProgress(nullptr, "failing", [](const ProgressCallback&) { throw MeshIoError("'x.obj': broken"); }),
               MeshIoError);
}

TEST(ReleaseOnWorker, FreesTheLastReferenceOffTheCallingThread) {
  struct Probe {
    explicit Probe(std::atomic<QThread*>* where) : freedOn(where) {}
    ~Probe() { freedOn->store(QThread::currentThread()); }
    std::atomic<QThread*>* freedOn;
  };
  std::atomic<QThread*> freedOn{nullptr};
  releaseOnWorker(std::make_shared<Probe>(&freedOn));
  ASSERT_TRUE(QTest::qWaitFor([&] { return freedOn.load() != nullptr; }, 10000));
  EXPECT_NE(freedOn.load(), QThread::currentThread());
}

}  // namespace
}  // namespace posemls::ui
