// read_regular_file: a regular file is read whole; anything else is refused
// at once, without blocking (a FIFO with no writer) or reading without end
// (a device).
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <string>

#include "swashplate/io/read_file.hpp"

namespace swashplate {
namespace {

class ReadRegularFile : public ::testing::Test {
 protected:
  void SetUp() override {
    char templ[] = "/tmp/swashplate-read-file-XXXXXX";
    ASSERT_NE(::mkdtemp(templ), nullptr);
    dir_ = templ;
  }
  void TearDown() override {
    for (const char* name : {"/small.toml", "/big.toml", "/fifo"}) ::unlink((dir_ + name).c_str());
    ::rmdir(dir_.c_str());
  }
  std::string write(const char* name, const std::string& text) {
    const std::string path = dir_ + name;
    std::FILE* f = std::fopen(path.c_str(), "wb");
    EXPECT_NE(f, nullptr);
    std::fwrite(text.data(), 1, text.size(), f);
    std::fclose(f);
    return path;
  }
  std::string dir_;
};

TEST_F(ReadRegularFile, ReadsARegularFileWhole) {
  std::string text = "left over", error;
  const std::string body = "gravity = 9.81\n" + std::string(20000, '#') + "\n";  // several read() calls
  ASSERT_TRUE(read_regular_file(write("/small.toml", body), 1 << 20, text, error)) << error;
  EXPECT_EQ(text, body);
}

TEST_F(ReadRegularFile, RefusesAFifoWithoutWaitingForAWriter) {
  const std::string path = dir_ + "/fifo";
  ASSERT_EQ(::mkfifo(path.c_str(), 0600), 0);
  // Without O_NONBLOCK this open would wait for a writer forever (the test
  // would hang; ctest's timeout would end it).
  std::string text, error;
  EXPECT_FALSE(read_regular_file(path, 1 << 20, text, error));
  EXPECT_EQ(error, "is not a regular file (a FIFO)");
}

TEST_F(ReadRegularFile, RefusesDevicesAndDirectories) {
  std::string text, error;
  EXPECT_FALSE(read_regular_file("/dev/zero", 1 << 20, text, error));
  EXPECT_EQ(error, "is not a regular file (a device)");
  EXPECT_FALSE(read_regular_file(dir_, 1 << 20, text, error));
  EXPECT_EQ(error, "cannot read: Is a directory");
}

TEST_F(ReadRegularFile, RefusesAFileBeyondTheLimitAndSaysWhyItCannotOpen) {
  std::string text, error;
  const std::string big = write("/big.toml", std::string(1001, 'x'));
  EXPECT_FALSE(read_regular_file(big, 1000, text, error));
  EXPECT_EQ(error, "larger than 1000 bytes");
  ASSERT_TRUE(read_regular_file(big, 1001, text, error)) << error;  // the limit itself is allowed
  EXPECT_EQ(text.size(), 1001u);
  EXPECT_FALSE(read_regular_file(dir_ + "/missing.toml", 1000, text, error));
  EXPECT_EQ(error, "cannot open: No such file or directory");
}

}  // namespace
}  // namespace swashplate
