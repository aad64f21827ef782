/**
 * @file HelperThread.h
 * @brief A second thread kept waiting for work, so that a caller can split a short task (a
 * triangular solve of a millisecond) in two without starting a thread each time.
 *
 * After each task the helper, and a caller waiting for it, spin for a while before they sleep:
 * the tasks of one factorization or solve follow each other within a millisecond, and waking a
 * sleeping thread took 25–65 µs here, against under 1 µs for a spinning one.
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

  /// Runs here on this thread and there on the helper at once, and returns when both are done.
  /// Neither may throw; one caller at a time.
  void runBoth(const std::function<void()>& here, const std::function<void()>& there);
  /// Whether the helper has no task: during runBoth's `here`, once `there` is done (the caller
  /// may then give it another with a nested runBoth).
  bool idle() const { return task == nullptr; }

private:
  void serve();

  /// The helper's task while it has one, else null.
  std::atomic<const std::function<void()>*> task{ nullptr };
  std::atomic<bool> stopping{ false };
  /// Set by each side before it sleeps, so that the other knows to wake it.
  std::atomic<bool> helperAsleep{ false };
  std::atomic<bool> callerAsleep{ false };
  std::mutex mutex;
  std::condition_variable wake;
  std::condition_variable finished;
  std::thread thread;
};
} // namespace strainmorph

#endif
