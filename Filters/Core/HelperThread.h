/**
 * @file HelperThread.h
 * @brief A second thread kept waiting for work, so that a caller can split a short task (a
 * triangular solve of a millisecond) in two without starting a thread each time.
 */
#ifndef strainmorph_HelperThread_h
#define strainmorph_HelperThread_h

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

private:
  void serve();

  std::mutex mutex;
  std::condition_variable wake;
  std::condition_variable finished;
  /// The helper's task while it has one, else null.
  const std::function<void()>* task = nullptr;
  bool stopping = false;
  std::thread thread;
};
} // namespace strainmorph

#endif
