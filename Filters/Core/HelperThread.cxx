#include "HelperThread.h"

#include <chrono>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif

namespace strainmorph
{
namespace
{
/// How long a side spins for the other before it sleeps: longer than the gaps between the tasks
/// of a factorization, short enough not to hold a core between frames.
constexpr std::chrono::microseconds spinTime(2000);

void pause()
{
#if defined(__x86_64__) || defined(__i386__)
  _mm_pause();
#else
  std::this_thread::yield();
#endif
}

/// Spins until done() holds or spinTime has passed; returns done().
template <typename Done>
bool spinUntil(const Done& done)
{
  const auto deadline = std::chrono::steady_clock::now() + spinTime;
  for (;;)
  {
    for (int i = 0; i < 64; ++i)
    {
      if (done())
      {
        return true;
      }
      pause();
    }
    if (std::chrono::steady_clock::now() > deadline)
    {
      return done();
    }
  }
}

/// Sleeps on `condition` until done() holds, with `asleep` set meanwhile. The other side sets
/// what done() reads before it reads `asleep`, and notifies under the mutex, so no wake is lost.
template <typename Done>
void sleepUntil(std::mutex& mutex, std::condition_variable& condition, std::atomic<bool>& asleep,
  const Done& done)
{
  std::unique_lock<std::mutex> lock(mutex);
  asleep = true;
  condition.wait(lock, done);
  asleep = false;
}

void notify(std::mutex& mutex, std::condition_variable& condition, const std::atomic<bool>& asleep)
{
  if (asleep)
  {
    std::lock_guard<std::mutex> lock(mutex);
    condition.notify_one();
  }
}
} // namespace

HelperThread::HelperThread()
  : thread([this] { serve(); })
{
}

HelperThread::~HelperThread()
{
  stopping = true;
  notify(mutex, wake, helperAsleep);
  thread.join();
}

void HelperThread::runBoth(const std::function<void()>& here, const std::function<void()>& there)
{
  task = &there;
  phase = Phase::Offered;
  notify(mutex, wake, helperAsleep);
  here();
  Phase offered = Phase::Offered;
  if (phase.compare_exchange_strong(offered, Phase::Idle))
  {
    there(); // taken back: the helper had not started it
    return;
  }
  const auto helperDone = [this] { return phase == Phase::Idle; };
  if (!spinUntil(helperDone))
  {
    sleepUntil(mutex, finished, callerAsleep, helperDone);
  }
}

void HelperThread::serve()
{
  const auto called = [this] { return phase == Phase::Offered || stopping; };
  for (;;)
  {
    // Spin a while for the next task (the tasks of a factorization come close), then sleep.
    if (!spinUntil(called))
    {
      sleepUntil(mutex, wake, helperAsleep, called);
    }
    Phase offered = Phase::Offered;
    if (phase.compare_exchange_strong(offered, Phase::Running))
    {
      (*task)();
      phase = Phase::Idle;
      notify(mutex, finished, callerAsleep);
    }
    else if (stopping)
    {
      return; // with no task left
    }
  }
}

void inParallel(HelperThread* helper, const std::function<void()>& first, const std::function<void()>& second)
{
  if (helper)
  {
    helper->runBoth(first, second);
  }
  else
  {
    first();
    second();
  }
}

void forBothShapes(HelperThread* helper, const std::function<void(int)>& task)
{
  inParallel(helper, [&]() { task(0); }, [&]() { task(1); });
}
} // namespace strainmorph
