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

class NoSkip : public ::testing::EmptyTestEventListener {
 public:
  void OnTestPartResult(const ::testing::TestPartResult& r) override {
    if (r.type() != ::testing::TestPartResult::kSkip || !no_skip()) return;
    const std::string why = r.message() ? r.message() : "";
    if (why.rfind("known case:", 0) == 0) return;
    const ::testing::TestInfo* t = ::testing::UnitTest::GetInstance()->current_test_info();
    std::fprintf(stderr, "SWASHPLATE_NO_SKIP=1: %s.%s was skipped (%s): a failure here\n",
                 t ? t->test_suite_name() : "?", t ? t->name() : "?", why.c_str());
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
};

const bool registered = [] {
  ::testing::UnitTest::GetInstance()->listeners().Append(new NoSkip);
  return true;
}();

}  // namespace
