// SPDX-License-Identifier: MIT
// Two pieces of work at once: f0 on the calling thread, f1 on a second one. An exception of
// either (out of memory) is rethrown on the calling thread after both have finished, not
// std::terminate.
#pragma once
#include <exception>
#include <thread>

namespace rmiq {

template <class F0, class F1>
void onTwoThreads(F0&& f0, F1&& f1) {
  std::exception_ptr failed;
  std::thread helper([&] {
    try {
      f1();
    } catch (...) {
      failed = std::current_exception();
    }
  });
  try {
    f0();
  } catch (...) {
    helper.join();
    throw;
  }
  helper.join();
  if (failed) std::rethrow_exception(failed);
}

}  // namespace rmiq
