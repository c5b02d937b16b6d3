#pragma once
// A DDS domain id per test, so that tests running in parallel (ctest -j) never see each other's
// samples: the test's index among all tests of its binary (sorted by name, so stable whatever the
// filter), plus a per-binary offset, plus a base derived from the build directory so that two
// build trees testing at the same time on one machine mostly stay apart. Always in 0..232.

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <functional>
#include <string>
#include <thread>
#include <vector>

namespace v2vlp::test {

inline int test_domain_id(int binary_offset) {
  const auto* unit = ::testing::UnitTest::GetInstance();
  std::vector<std::string> names;
  for (int i = 0; i < unit->total_test_suite_count(); ++i) {
    const auto* suite = unit->GetTestSuite(i);
    for (int j = 0; j < suite->total_test_count(); ++j)
      names.push_back(std::string(suite->name()) + "." + suite->GetTestInfo(j)->name());
  }
  std::sort(names.begin(), names.end());
  const auto* info = unit->current_test_info();
  const std::string me = std::string(info->test_suite_name()) + "." + info->name();
  const int index = static_cast<int>(std::find(names.begin(), names.end(), me) - names.begin());
#ifdef V2VLP_TEST_BUILD_DIR
  const int base = static_cast<int>(std::hash<std::string>{}(V2VLP_TEST_BUILD_DIR) % 233);
#else
  const int base = 0;
#endif
  return (base + binary_offset + index) % 233;
}

// Polls done() every 5 ms until it holds (true) or the timeout passes (false): DDS delivery and
// discovery are asynchronous.
template <class F>
bool wait_until(F done, std::chrono::steady_clock::duration timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (!done()) {
    if (std::chrono::steady_clock::now() > end) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

}  // namespace v2vlp::test
