// main() of every GoogleTest executable: GoogleTest's own, plus the machine's load after each
// failed test (failure_context.hpp).
#include <gtest/gtest.h>

#include <cstdio>

#include "failure_context.hpp"

namespace {

class LoadOnFailure : public ::testing::EmptyTestEventListener {
  void OnTestEnd(const ::testing::TestInfo& info) override {
    if (info.result() != nullptr && info.result()->Failed()) {
      std::printf("[ context  ] %s.%s failed with the machine at %s\n", info.test_suite_name(),
                  info.name(), contourd::fakes::machine_load().c_str());
    }
  }
};

}  // namespace

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  ::testing::UnitTest::GetInstance()->listeners().Append(new LoadOnFailure);  // owned by gtest
  return RUN_ALL_TESTS();
}
