// The one atomic writer: exact bytes, the old file or folder replaced whole, and on any failure
// a one-line error naming the path (never "...: Success") and no temp file or staging folder left.
#include "core/atomic_file.h"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include "tests/core/error_of.h"

#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>

#include "core/error.h"

namespace fs = std::filesystem;
using namespace toponav;

namespace {

fs::path fresh(const std::string& name) {
  const fs::path p = fs::path(TOPONAV_TEST_OUTPUT) / "core_atomic_file" / name;
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

std::string read(const fs::path& f) {
  std::ifstream in(f, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

/// Names in `dir` that are toponav temp or staging names: must be none after any write.
int leftovers(const fs::path& dir) {
  int n = 0;
  for (const auto& e : fs::directory_iterator(dir)) n += is_temp_name(e.path().filename().string());
  return n;
}

using test::error_of;

void expect_one_line_naming(const std::string& msg, const fs::path& path) {
  EXPECT_EQ(msg.rfind(path.string() + ": ", 0), 0u) << msg;
  EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
  EXPECT_EQ(msg.find("Success"), std::string::npos) << msg;
}

}  // namespace

TEST(AtomicFile, WritesTheBytesAndReplacesAnOldFile) {
  const fs::path dir = fresh("bytes");
  const std::string bytes("a\0b\r\n\xff", 6);  // binary: no text-mode translation
  write_file_atomically(dir / "f.bin", "old");
  write_file_atomically(dir / "f.bin", bytes);
  EXPECT_EQ(read(dir / "f.bin"), bytes);
  write_file_atomically(dir / "durable.bin", bytes, /*durable=*/true);
  EXPECT_EQ(read(dir / "durable.bin"), bytes);
  EXPECT_EQ(leftovers(dir), 0);
}

// A name of 234..255 bytes is legal, but its temp name (".<name>.tmp-<16 hex>", 22 bytes more)
// was not: "cannot create a temp file in .: File name too long". The temp name cuts the part it
// repeats; files and staging folders of 255-byte names are written, and nothing is left.
TEST(AtomicFile, NamesUpToTheFileNameLimitAreWritten) {
  const fs::path dir = fresh("long_names");
  for (size_t n : {200, 234, 250, 255}) {
    const fs::path f = dir / (std::string(n - 4, 'a') + ".bin");
    ASSERT_NO_THROW(write_file_atomically(f, "x")) << n;
    EXPECT_EQ(read(f), "x");
    const fs::path d = dir / std::string(n, 'd');
    {
      StagingDir s(d);
      EXPECT_TRUE(is_temp_name(s.path().filename().string())) << s.path();
      write_file_atomically(s.path() / "inside", "y");
      s.commit();
    }
    EXPECT_EQ(read(d / "inside"), "y");
  }
  EXPECT_EQ(leftovers(dir), 0);
}

TEST(AtomicFile, CreatesMissingFolders) {
  const fs::path dir = fresh("parents");
  write_file_atomically(dir / "a" / "b" / "f.txt", "x");
  EXPECT_EQ(read(dir / "a" / "b" / "f.txt"), "x");
}

TEST(AtomicFile, StreamWriterThatThrowsLeavesNothing) {
  const fs::path dir = fresh("throws");
  write_file_atomically(dir / "f.txt", "kept");
  EXPECT_THROW(write_stream_atomically(dir / "f.txt",
                                       [](std::ostream& out) {
                                         out << "half";
                                         throw std::runtime_error("disk on fire");
                                       }),
               std::runtime_error);
  EXPECT_EQ(read(dir / "f.txt"), "kept");
  EXPECT_EQ(leftovers(dir), 0);
}

TEST(AtomicFile, FailuresAreOneLineNamingThePath) {
  const fs::path dir = fresh("failures");
  write_file_atomically(dir / "plain", "a file");
  // Under a regular file: refused even for root, whose permissions are not enforced.
  const fs::path under_file = dir / "plain" / "f.txt";
  expect_one_line_naming(error_of([&] { write_file_atomically(under_file, "x"); }), under_file);
  // Onto a folder.
  fs::create_directories(dir / "folder" / "inside");
  expect_one_line_naming(error_of([&] { write_file_atomically(dir / "folder", "x"); }), dir / "folder");
  EXPECT_TRUE(fs::is_directory(dir / "folder" / "inside"));
  EXPECT_EQ(read(dir / "plain"), "a file");
  EXPECT_EQ(leftovers(dir), 0);
}

TEST(AtomicFile, CommitFailureKeepsTheReasonAndRemovesTheTempFile) {
  const fs::path dir = fresh("commit");
  fs::create_directories(dir / "target" / "inside");
  const fs::path tmp = make_temp_file_beside(dir / "target", ".png");
  EXPECT_TRUE(is_temp_name(tmp.filename().string()));
  EXPECT_EQ(tmp.extension(), ".png");
  const std::string msg = error_of([&] { commit_file(tmp, dir / "target"); });
  expect_one_line_naming(msg, dir / "target");
  EXPECT_NE(msg.find("directory"), std::string::npos) << msg;  // the rename's own reason
  EXPECT_FALSE(fs::exists(tmp));
}

TEST(AtomicFile, TempNames) {
  EXPECT_TRUE(is_temp_name(".results.tmp-0123456789abcdef"));
  EXPECT_TRUE(is_temp_name(".v.mp4.tmp-0123456789abcdef.mp4"));  // a video being encoded
  EXPECT_TRUE(is_temp_name(".results.tmp-0123456789abcdef.old"));  // an output being replaced
  // a user's hidden files of temp-like shapes (older builds' staging names): never ours, so never
  // deleted with an output folder they lie in
  EXPECT_FALSE(is_temp_name(".bldg_c.tmp123"));
  EXPECT_FALSE(is_temp_name(".notes.tmp1"));
  EXPECT_FALSE(is_temp_name(".photos.tmp-2023"));
  EXPECT_FALSE(is_temp_name(".photos.tmp-2023-12"));
  EXPECT_FALSE(is_temp_name(".results.tmp-0123456789abcdef-notes"));
  EXPECT_TRUE(is_temp_name(".results.tmp-lock"));  // an output's lock (core/output_path.h)
  EXPECT_FALSE(is_temp_name(".results.tmp-locks"));
  EXPECT_FALSE(is_temp_name("results.json"));
  EXPECT_FALSE(is_temp_name(".hidden"));
  EXPECT_FALSE(is_temp_name("notes.tmp"));  // a user's file, not hidden
  EXPECT_FALSE(is_temp_name(".tmp"));        // a user's hidden scratch folder
  EXPECT_FALSE(is_temp_name(".notes.tmp"));
  EXPECT_FALSE(is_temp_name(".draft.tmp-notes"));
}

// An error inside a staging folder names the output it stands for, a staging folder made inside
// another (gen's building inside gen's --out) by both: no hidden staging name is left in it.
TEST(StagingDir, MessagesNameTheFinalPathsOfNestedStagingFolders) {
  const fs::path dir = fresh("final_names");
  StagingDir outer(dir / "out");
  StagingDir inner(outer.path() / "b1");
  const std::string msg = with_final_paths((inner.path() / "mesh.glb").string() + ": cannot write: No space left on device; " +
                                           (outer.path() / "x").string());
  EXPECT_EQ(msg, (dir / "out" / "b1" / "mesh.glb").string() + ": cannot write: No space left on device; " + (dir / "out" / "x").string());
  EXPECT_EQ(with_final_paths("nothing staged here"), "nothing staged here");
}

TEST(StagingDir, RemovedWhenNotCommitted) {
  const fs::path dir = fresh("staging_dropped");
  fs::path staged;
  try {
    StagingDir s(dir / "out");
    staged = s.path();
    write_file_atomically(s.path() / "half.json", "{");
    throw std::runtime_error("work failed");
  } catch (const std::runtime_error&) {
  }
  EXPECT_FALSE(staged.empty());
  EXPECT_FALSE(fs::exists(staged));
  EXPECT_FALSE(fs::exists(dir / "out"));
  EXPECT_TRUE(fs::is_empty(dir));
}

TEST(StagingDir, CommitPutsTheFolderInPlaceAndReplacesTheOldOne) {
  const fs::path dir = fresh("staging_commit");
  {
    StagingDir s(dir / "out/");  // a trailing slash names the same folder
    write_file_atomically(s.path() / "old.json", "1");
    s.commit();
  }
  EXPECT_EQ(read(dir / "out" / "old.json"), "1");
  {
    StagingDir s(dir / "out");
    write_file_atomically(s.path() / "new.json", "2");
    s.commit();
  }
  EXPECT_EQ(read(dir / "out" / "new.json"), "2");
  EXPECT_FALSE(fs::exists(dir / "out" / "old.json"));  // replaced whole, not merged
  EXPECT_EQ(leftovers(dir), 0);
  // A file in the folder's place (the caller's --force) is replaced too.
  write_file_atomically(dir / "was_a_file", "x");
  {
    StagingDir s(dir / "was_a_file");
    write_file_atomically(s.path() / "a.json", "3");
    s.commit();
  }
  EXPECT_EQ(read(dir / "was_a_file" / "a.json"), "3");
  EXPECT_EQ(leftovers(dir), 0);
}

TEST(StagingDir, CannotBeMadeUnderAFile) {
  const fs::path dir = fresh("staging_under_file");
  write_file_atomically(dir / "plain", "x");
  const std::string msg = error_of([&] { StagingDir s(dir / "plain" / "out"); });
  expect_one_line_naming(msg, dir / "plain" / "out");
}

// A FIFO or a device at the target is not a file toponav wrote: renaming over it replaced
// /dev/null with a PNG (found by a hostile-input sweep). Refused, the target untouched. A symbolic
// link is written through: the file or folder it names is replaced, the link stays.
TEST(AtomicFile, RefusesDevicesAndFifosAndWritesThroughLinks) {
  const fs::path dir = fresh("special");
  const fs::path fifo = dir / "pipe";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0666), 0);
  const std::string m1 = error_of([&] { write_file_atomically(fifo, "png"); });
  expect_one_line_naming(m1, fifo);
  EXPECT_NE(m1.find("FIFO"), std::string::npos) << m1;
  EXPECT_TRUE(fs::is_fifo(fs::symlink_status(fifo)));
  EXPECT_NE(error_of([&] { write_file_atomically("/dev/null", "png"); }).find("device"), std::string::npos);
  const fs::path tmp = make_temp_file_beside(dir / "x.bin");
  expect_one_line_naming(error_of([&] { commit_file(tmp, fifo); }), fifo);
  EXPECT_FALSE(fs::exists(tmp));

  std::ofstream(dir / "old.png") << "old";
  const fs::path link = dir / "link.png";
  fs::create_symlink("old.png", link);
  write_file_atomically(link, "new");
  EXPECT_TRUE(fs::is_symlink(fs::symlink_status(link)));
  EXPECT_EQ(read(dir / "old.png"), "new");
  fs::create_symlink("nothing.png", dir / "dangling.png");
  EXPECT_NE(error_of([&] { write_file_atomically(dir / "dangling.png", "x"); }).find("symbolic link to nothing"),
            std::string::npos);

  // a results folder behind a link: the folder is replaced, the link stays
  fs::create_directories(dir / "real");
  std::ofstream(dir / "real" / "old.json") << "{}";
  fs::create_directory_symlink("real", dir / "results");
  {
    StagingDir s(dir / "results");
    std::ofstream(s.path() / "a.json") << "{}";
    s.commit();
  }
  EXPECT_TRUE(fs::is_symlink(fs::symlink_status(dir / "results")));
  EXPECT_TRUE(fs::exists(dir / "real" / "a.json"));
  EXPECT_FALSE(fs::exists(dir / "real" / "old.json"));
  EXPECT_EQ(leftovers(dir), 0);
}
