// Atomic writes: the previous file survives every failure, and no temporary file is left.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>

#include "io/atomic_file.h"

namespace wcsph::io {
namespace {

namespace fs = std::filesystem;

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::path(WCSPH_TEST_WORK_DIR) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(AtomicFile, WritesAndReplacesWhole) {
  const fs::path dir = fresh_dir("replace");
  write_atomic(dir / "a.txt", [](std::ostream& o) { o << "first"; });
  EXPECT_EQ(read_text(dir / "a.txt"), "first");
  write_atomic(dir / "a.txt", [](std::ostream& o) { o << "second, longer"; });
  EXPECT_EQ(read_text(dir / "a.txt"), "second, longer");
  EXPECT_FALSE(fs::exists(temporary_path(dir / "a.txt")));
}

TEST(AtomicFile, FailedWriteKeepsThePreviousFile) {
  const fs::path dir = fresh_dir("failed");
  write_atomic(dir / "a.txt", [](std::ostream& o) { o << "first"; });
  EXPECT_THROW(write_atomic(dir / "a.txt",
                            [](std::ostream& o) {
                              o << "partial";
                              o.setstate(std::ios::badbit);  // a failing device
                            }),
               IoError);
  EXPECT_EQ(read_text(dir / "a.txt"), "first");
  EXPECT_FALSE(fs::exists(dir / "a.txt.tmp"));
}

// The writer's own exception passes through unchanged, and the half-written file goes.
TEST(AtomicFile, AThrowingWriterLeavesNothing) {
  const fs::path dir = fresh_dir("throwing");
  write_atomic(dir / "a.txt", [](std::ostream& o) { o << "first"; });
  EXPECT_THROW(write_atomic(dir / "a.txt",
                            [](std::ostream& o) {
                              o << "partial";
                              throw std::logic_error("encoder failed");
                            }),
               std::logic_error);
  EXPECT_EQ(read_text(dir / "a.txt"), "first");
  EXPECT_FALSE(fs::exists(dir / "a.txt.tmp"));
}

TEST(AtomicFile, AMissingFolderIsNamed) {
  const fs::path dir = fresh_dir("missing");
  try {
    write_atomic(dir / "no" / "b.txt", [](std::ostream& o) { o << "x"; });
    FAIL() << "wrote into a folder that does not exist";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("b.txt.tmp"), std::string::npos) << e.what();
  }
}

// Another program's output (ffmpeg's movie) is committed the same way.
TEST(AtomicFile, CommitRenamesAnotherProgramsOutput) {
  const fs::path dir = fresh_dir("commit");
  std::ofstream(temporary_path(dir / "m.mp4")) << "movie";
  commit_temporary(dir / "m.mp4");
  EXPECT_EQ(read_text(dir / "m.mp4"), "movie");
  EXPECT_FALSE(fs::exists(temporary_path(dir / "m.mp4")));
  try {
    commit_temporary(dir / "none.mp4");
    FAIL() << "committed a file that was never written";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("none.mp4"), std::string::npos) << e.what();
  }
  std::ofstream(temporary_path(dir / "bad.mp4")) << "half";
  discard_temporary(dir / "bad.mp4");
  EXPECT_FALSE(fs::exists(temporary_path(dir / "bad.mp4")));
  EXPECT_FALSE(fs::exists(dir / "bad.mp4"));
}

}  // namespace
}  // namespace wcsph::io
