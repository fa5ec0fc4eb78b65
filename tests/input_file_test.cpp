// Tests for include/swelldem/io/input_file.hpp: an input is a regular,
// readable file, or a refusal that names the path and the file's role.
#include "swelldem/io/input_file.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <fstream>

#include <gtest/gtest.h>

#include "support/cli.hpp"
#include "support/refusal.hpp"
#include "swelldem/error.hpp"

namespace swelldem::io {
namespace {

// Expects `p` refused as a scene file: a message that starts with the path and the file's role and
// holds `fragment`.
void expect_refused(const std::filesystem::path& p, const std::string& fragment) {
  SCOPED_TRACE(p.string());
  if (const auto what = test::expect_refusal([&] { require_regular_file(p, "scene file"); }, {fragment})) {
    EXPECT_EQ(what->rfind(p.string() + ": cannot open the scene file: ", 0), 0u) << *what;
  }
}

TEST(InputFile, RefusesMissingDirectoryFifoAndDevice) {
  const auto dir = test::scratch_dir("input_file");
  expect_refused(dir / "none.toml", "does not exist");
  expect_refused(dir, "directory");
  const auto fifo = dir / "fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  expect_refused(fifo, "FIFO");  // never opened: reading it would block
  expect_refused("/dev/null", "device");
  expect_refused("", "no file name");
}

TEST(InputFile, RefusesAnUnreadableFile) {
  if (::geteuid() == 0) GTEST_SKIP() << "root reads every file";
  const auto dir = test::scratch_dir("input_file_mode");
  const auto p = dir / "locked.csv";
  std::ofstream(p) << "a\n";
  ::chmod(p.c_str(), 0);
  expect_refused(p, "cannot be opened for reading");
}

TEST(InputFile, ReadsTheBytesOfARegularFileAndFollowsLinks) {
  const auto dir = test::scratch_dir("input_file_read");
  const auto p = dir / "a.csv";
  std::ofstream(p, std::ios::binary) << std::string("x,y\n1,\0" "2\n", 8);
  std::filesystem::create_symlink(p, dir / "link.csv");
  EXPECT_EQ(read_input_file(dir / "link.csv", "CSV"), std::string("x,y\n1,\0" "2\n", 8));
  EXPECT_FALSE(input_file_problem(p).has_value());
}

}  // namespace
}  // namespace swelldem::io
