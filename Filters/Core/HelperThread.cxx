#include "HelperThread.h"

namespace strainmorph
{
HelperThread::HelperThread()
  : thread([this] { serve(); })
{
}

HelperThread::~HelperThread()
{
  {
    std::lock_guard<std::mutex> lock(mutex);
    stopping = true;
  }
  wake.notify_one();
  thread.join();
}

void HelperThread::runBoth(const std::function<void()>& here, const std::function<void()>& there)
{
  {
    std::lock_guard<std::mutex> lock(mutex);
    task = &there;
  }
  wake.notify_one();
  here();
  std::unique_lock<std::mutex> lock(mutex);
  finished.wait(lock, [this] { return task == nullptr; });
}

void HelperThread::serve()
{
  std::unique_lock<std::mutex> lock(mutex);
  for (;;)
  {
    wake.wait(lock, [this] { return task != nullptr || stopping; });
    if (task == nullptr)
    {
      return; // stopping, with no task left
    }
    lock.unlock();
    (*task)();
    lock.lock();
    task = nullptr;
    finished.notify_one();
  }
}
} // namespace strainmorph
