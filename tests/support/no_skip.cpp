// SWASHPLATE_NO_SKIP=1 (scripts/test sets it; CI installs every dependency)
// turns a skipped GoogleTest test into a failure: the binary exits with
// status 1 after naming the skip. A skip whose message starts with
// "known case:" (a documented case, docs/testing.md) stays a skip. Linked
// into every GoogleTest binary of tests/ (tests/CMakeLists.txt); the
// listener registers itself before main().
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

namespace {

bool no_skip() {
  const char* v = std::getenv("SWASHPLATE_NO_SKIP");
  return v && std::strcmp(v, "1") == 0;
}

// The test's name is kept from OnTestStart: OnTestPartResult runs while
// GoogleTest holds the UnitTest's (non-recursive) mutex, so asking it for
// current_test_info() there deadlocks (tests/support/check_no_skip.py runs a
// binary that really skips).
class NoSkip : public ::testing::EmptyTestEventListener {
 public:
  void OnTestStart(const ::testing::TestInfo& t) override {
    name_ = std::string(t.test_suite_name()) + "." + t.name();
  }
  void OnTestPartResult(const ::testing::TestPartResult& r) override {
    if (r.type() != ::testing::TestPartResult::kSkip || !no_skip()) return;
    const std::string why = r.message() ? r.message() : "";
    if (why.rfind("known case:", 0) == 0) return;
    std::fprintf(stderr, "SWASHPLATE_NO_SKIP=1: %s was skipped (%s): a failure here\n", name_.c_str(), why.c_str());
    ++skipped_;
  }
  void OnTestProgramEnd(const ::testing::UnitTest&) override {
    if (skipped_ == 0) return;
    std::fflush(stdout);
    std::fflush(stderr);
    std::_Exit(1);
  }

 private:
  int skipped_ = 0;
  std::string name_ = "?";
};

const bool registered = [] {
  ::testing::UnitTest::GetInstance()->listeners().Append(new NoSkip);
  return true;
}();

}  // namespace
