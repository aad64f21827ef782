/**
 * @file HelperThread.h
 * @brief A second thread kept waiting for work, so that a caller can split a short task (a
 * triangular solve of a millisecond) in two without starting a thread each time.
 *
 * After each task the helper, and a caller waiting for it, spin for a while before they sleep:
 * the tasks of one factorization or solve follow each other within a millisecond, and waking a
 * sleeping thread took 25–65 µs here, against under 1 µs for a spinning one.
 *
 * A task the helper has not started by the time the caller's own part is done is taken back
 * and run by the caller: on a machine busy with other work the helper may wait milliseconds for
 * a core, and waiting for it made two threads five to ten times slower than one (the meshing of
 * a 310-point pair beside two busy processes: 9.7 s against 1.7 s on one thread).
 */
#ifndef strainmorph_HelperThread_h
#define strainmorph_HelperThread_h

#include <atomic>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <thread>

namespace strainmorph
{
class HelperThread
{
public:
  HelperThread();
  /// Waits for the helper to finish and stops it.
  ~HelperThread();
  HelperThread(const HelperThread&) = delete;
  HelperThread& operator=(const HelperThread&) = delete;

  /// Runs here on this thread and there on the helper at once (or there after here, on this
  /// thread, when the helper has not started it by then), and returns when both are done.
  /// Neither may throw, nor wait for the other; one caller at a time.
  void runBoth(const std::function<void()>& here, const std::function<void()>& there);
  /// Whether the helper has no task: during runBoth's `here`, once `there` is done (the caller
  /// may then give it another with a nested runBoth).
  bool idle() const { return phase == Phase::Idle; }

private:
  void serve();

  /// Idle: no task. Offered: task set, started by neither thread (the first to claim it runs
  /// it). Running: the helper runs it.
  enum class Phase
  {
    Idle,
    Offered,
    Running
  };
  std::atomic<Phase> phase{ Phase::Idle };
  /// The task offered or running; written before phase becomes Offered.
  const std::function<void()>* task = nullptr;
  std::atomic<bool> stopping{ false };
  /// Set by each side before it sleeps, so that the other knows to wake it.
  std::atomic<bool> helperAsleep{ false };
  std::atomic<bool> callerAsleep{ false };
  std::mutex mutex;
  std::condition_variable wake;
  std::condition_variable finished;
  std::thread thread;
};

/// Runs first and second: at once, on this thread and on helper, when there is a helper (as
/// runBoth does); else one after the other.
void inParallel(HelperThread* helper, const std::function<void()>& first, const std::function<void()>& second);

/// Runs task(0) and task(1), for the source and the target shape, as inParallel does.
void forBothShapes(HelperThread* helper, const std::function<void(int)>& task);
} // namespace strainmorph

#endif
