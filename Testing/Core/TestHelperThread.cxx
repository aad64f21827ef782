#include "HelperThread.h"

#include <catch2/catch.hpp>

#include <atomic>
#include <chrono>
#include <thread>
#include <vector>

using namespace strainmorph;

TEST_CASE("runBoth runs each part once and returns with both done, whatever the gaps", "[threads]")
{
  HelperThread helper;
  std::vector<int> written(64, 0);
  int calls = 0;
  std::atomic<int> hereRuns{ 0 };
  std::atomic<int> thereRuns{ 0 };
  // Calls close together (the helper spinning) and after gaps longer than its spin (asleep: a
  // lost wake-up would hang here); parts from nothing to a few microseconds, so that the helper
  // sometimes starts its part first and sometimes finds it taken back.
  for (const auto& [gapMicroseconds, count] : { std::pair{ 0, 20000 }, std::pair{ 50, 40 },
         std::pair{ 5000, 40 } })
  {
    for (int call = 0; call < count; ++call, ++calls)
    {
      std::this_thread::sleep_for(std::chrono::microseconds(gapMicroseconds));
      const int work = call % 7 * 40;
      volatile int sink = 0;
      helper.runBoth(
        [&] {
          for (int i = 0; i < work; ++i)
          {
            sink = sink + i;
          }
          ++hereRuns;
        },
        [&] {
          written[calls % 64] = calls; // plain writes: seen by the caller once runBoth returns
          ++thereRuns;
        });
      REQUIRE(written[calls % 64] == calls);
      REQUIRE(helper.idle());
    }
  }
  CHECK(hereRuns == calls);
  CHECK(thereRuns == calls);
}

TEST_CASE("A part the helper has not started is run by the caller", "[threads]")
{
  HelperThread helper;
  const std::thread::id caller = std::this_thread::get_id();
  int onCaller = 0;
  int onHelper = 0;
  for (int call = 0; call < 50; ++call)
  {
    // The helper falls asleep after 2 ms without work; waking it takes tens of microseconds,
    // while the caller's own part here is empty: the caller takes the other part back first.
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    std::thread::id ranOn;
    helper.runBoth([] {}, [&] { ranOn = std::this_thread::get_id(); });
    (ranOn == caller ? onCaller : onHelper) += 1;
  }
  CHECK(onCaller > 0);
  // Given a part long enough to wake it, the helper takes its own.
  std::atomic<bool> helperStarted{ false };
  std::thread::id ranOn;
  helper.runBoth(
    [&] {
      const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
      while (!helperStarted && std::chrono::steady_clock::now() < deadline)
      {
        std::this_thread::yield();
      }
    },
    [&] {
      helperStarted = true;
      ranOn = std::this_thread::get_id();
    });
  CHECK(ranOn != caller);
}
