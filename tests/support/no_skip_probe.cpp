// A GoogleTest binary that skips, for the ctest test build.no_skip
// (tests/support/check_no_skip.py): with SWASHPLATE_NO_SKIP=1 the listener of
// no_skip.cpp must turn the plain skip into exit status 1 and leave the
// "known case:" skip a skip. Not a test of the library: never discovered.
#include <gtest/gtest.h>

TEST(Probe, PlainSkip) { GTEST_SKIP() << "the probe skips"; }

TEST(Probe, KnownCase) { GTEST_SKIP() << "known case: the probe's documented skip"; }

TEST(Probe, Runs) { EXPECT_EQ(1 + 1, 2); }
