// "Outputs are the user's" (DESIGN.md): --out checked before any work; a folder is replaced only
// when everything in it is what the command writes; one-line refusals naming the path.
#include "core/output_path.h"

#include <gtest/gtest.h>

#include "tests/core/error_of.h"
#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "core/atomic_file.h"
#include "core/error.h"

namespace fs = std::filesystem;
using namespace toponav;

namespace {

const OutputLayout kEvalLayout{{"results.json"}, {"outcomes.json"}, {"metrics.json"}, {"traces", true}};
const OutputLayout kBuildings{{"*", true, "connectivity.json"}};

fs::path fresh(const std::string& name) {
  const fs::path p = fs::path(TOPONAV_TEST_OUTPUT) / "core_output_path" / name;
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

void touch(const fs::path& f) {
  fs::create_directories(f.parent_path());
  std::ofstream(f) << "x";
}

using test::error_of;

void expect_one_line(const std::string& msg) { EXPECT_EQ(msg.find('\n'), std::string::npos) << msg; }

}  // namespace

TEST(OutputFolder, TrailingSlashNamesTheSameFolder) {
  const fs::path dir = fresh("slash");
  EXPECT_EQ(check_output_folder(dir / "results/", kEvalLayout, false), dir / "results");
  EXPECT_EQ(check_output_folder((dir / "results").string() + "//", kEvalLayout, false), dir / "results");
  EXPECT_EQ(without_trailing_slash("/"), "/");
}

TEST(OutputFolder, MissingFolderAndParentsAreFine) {
  const fs::path dir = fresh("missing");
  EXPECT_EQ(check_output_folder(dir / "a" / "b" / "c", kEvalLayout, false), dir / "a" / "b" / "c");
  EXPECT_FALSE(fs::exists(dir / "a"));  // checked, not made: a refused run writes nothing
}

TEST(OutputFolder, ParentThatIsAFileIsRefused) {
  const fs::path dir = fresh("parent_file");
  touch(dir / "plain");
  const std::string msg = error_of([&] { check_output_folder(dir / "plain" / "sub" / "out", kEvalLayout, true); });
  EXPECT_NE(msg.find((dir / "plain").string() + " is a file"), std::string::npos) << msg;
  expect_one_line(msg);
}

TEST(OutputFolder, ReadOnlyParentIsRefused) {
  if (::geteuid() == 0) GTEST_SKIP() << "running as root: folder permissions are not enforced (the parent-is-a-file case covers refusal)";
  const fs::path dir = fresh("read_only");
  fs::create_directories(dir / "locked");
  ::chmod((dir / "locked").c_str(), 0555);
  const std::string msg = error_of([&] { check_output_folder(dir / "locked" / "out", kEvalLayout, false); });
  ::chmod((dir / "locked").c_str(), 0755);
  EXPECT_NE(msg.find("cannot write in"), std::string::npos) << msg;
  expect_one_line(msg);
}

TEST(OutputFolder, OwnEarlierOutputIsAccepted) {
  const fs::path dir = fresh("own");
  touch(dir / "r" / "results.json");
  touch(dir / "r" / "metrics.json");
  touch(dir / "r" / "traces" / "a.json");
  fs::create_directories(dir / "r" / ".r.tmp-0123456789abcdef");  // an interrupted run's leftover
  EXPECT_EQ(check_output_folder(dir / "r", kEvalLayout, false), dir / "r");
  fs::create_directories(dir / "empty");
  EXPECT_EQ(check_output_folder(dir / "empty", kEvalLayout, false), dir / "empty");
}

TEST(OutputFolder, FolderOfOtherFilesIsRefusedUnlessForced) {
  const fs::path dir = fresh("foreign");
  touch(dir / "results" / "gpm" / "metrics.json");
  touch(dir / "results" / "oracle" / "metrics.json");
  const std::string msg = error_of([&] { check_output_folder(dir / "results", kEvalLayout, false); });
  EXPECT_EQ(msg, (dir / "results").string() +
                     ": exists and holds files toponav did not write (gpm/, oracle/); choose another --out or pass --force");
  EXPECT_EQ(check_output_folder(dir / "results", kEvalLayout, true), dir / "results");
  EXPECT_TRUE(fs::exists(dir / "results" / "gpm" / "metrics.json"));  // a check never deletes
}

TEST(OutputFolder, ManyForeignEntriesAreCounted) {
  const fs::path dir = fresh("many");
  for (int i = 0; i < 8; ++i) touch(dir / "out" / ("note" + std::to_string(i) + ".txt"));
  const std::string msg = error_of([&] { check_output_folder(dir / "out", kEvalLayout, false); });
  EXPECT_NE(msg.find("note4.txt, and 3 more"), std::string::npos) << msg;
}

TEST(OutputFolder, FileWhereTheFolderGoesIsRefusedUnlessForced) {
  const fs::path dir = fresh("file_in_place");
  touch(dir / "results");
  const std::string msg = error_of([&] { check_output_folder(dir / "results", kEvalLayout, false); });
  EXPECT_NE(msg.find("exists and is a file"), std::string::npos) << msg;
  expect_one_line(msg);
  EXPECT_EQ(check_output_folder(dir / "results", kEvalLayout, true), dir / "results");
}

TEST(OutputFolder, DotNamesNoFolder) {
  EXPECT_THROW(check_output_folder(".", kEvalLayout, false), Error);
  EXPECT_THROW(check_output_folder("a/..", kEvalLayout, false), Error);
  EXPECT_THROW(check_output_folder("", kEvalLayout, false), Error);
}

TEST(OutputLayout, PatternsAndRequiredFiles) {
  const fs::path dir = fresh("layout");
  touch(dir / "b1" / "connectivity.json");
  fs::create_directories(dir / "not_a_building");
  touch(dir / ".hidden" / "connectivity.json");
  touch(dir / "frame_0003.png");
  touch(dir / "notes.txt");
  EXPECT_TRUE(layout_covers(kBuildings, dir / "b1"));
  EXPECT_FALSE(layout_covers(kBuildings, dir / "not_a_building"));
  EXPECT_FALSE(layout_covers(kBuildings, dir / ".hidden"));  // '*' never matches a hidden name
  EXPECT_FALSE(layout_covers(kBuildings, dir / "frame_0003.png"));  // a file, not a folder
  const OutputLayout frames{{"frame_*.png"}};
  EXPECT_TRUE(layout_covers(frames, dir / "frame_0003.png"));
  EXPECT_FALSE(layout_covers(frames, dir / "notes.txt"));
  EXPECT_FALSE(layout_covers(frames, dir / "b1"));
}

// A user's file inside a folder toponav writes (traces/, runs/<row>/, a building folder) was
// deleted with the folder: only the top level was looked at (found by a hostile-input sweep).
TEST(OutputLayout, FoldersAreCheckedAllTheWayDown) {
  const OutputLayout runs{{"table.json"},
                          OutputEntry::folder_of("runs", {OutputEntry::folder_of("*", {{"results.json"}, OutputEntry::folder_of("traces", {OutputEntry::file("*.json", OutputKind::kTrace)})})})};
  const fs::path dir = fresh("nested");
  touch(dir / "out" / "table.json");
  fs::create_directories(dir / "out" / "runs" / "G" / "traces");
  std::ofstream(dir / "out" / "runs" / "G" / "traces" / "0_0.json") << "{\"agent\":{\"seed\":0},\"steps\":[]}\n";
  touch(dir / "out" / "runs" / "G" / "results.json");
  EXPECT_EQ(check_output_folder(dir / "out", runs, false), dir / "out");  // all of it toponav's
  std::ofstream(dir / "out" / "runs" / "G" / "traces" / "notes.txt") << "mine";
  fs::create_directories(dir / "out" / "runs" / "G" / "traces" / "mine");
  std::ofstream(dir / "out" / "runs" / "G" / "traces" / "1_0.json") << "{\"my\": \"own json\"}";
  const std::string msg = error_of([&] { check_output_folder(dir / "out", runs, false); });
  EXPECT_NE(msg.find("holds files toponav did not write (runs/G/traces/1_0.json, runs/G/traces/mine/, runs/G/traces/notes.txt)"),
            std::string::npos) << msg;
  expect_one_line(msg);
  EXPECT_FALSE(layout_covers(runs, dir / "out" / "runs"));
  EXPECT_EQ(check_output_folder(dir / "out", runs, true), dir / "out");  // --force takes them
  // a folder declared without checks_inside (a cache's own folders) holds anything
  const OutputLayout cache{{"textures", true}};
  touch(dir / "cache" / "textures" / "anything.bin");
  EXPECT_EQ(check_output_folder(dir / "cache", cache, false), dir / "cache");
}

// Frames are frame_<digits>.png and PNGs of toponav's encoder: "frame_1_notes.png", or a text
// file named like a frame, was deleted with the frames folder.
TEST(OutputLayout, PatternsOfDigitsAndTheBytesOfAKind) {
  const OutputLayout frames{OutputEntry::file("frame_+([0-9]).png", OutputKind::kPng)};
  const fs::path dir = fresh("frames");
  std::ofstream(dir / "frame_0001.png") << "\x89PNG\r\n\x1a\n";
  std::ofstream(dir / "frame_12345.png") << "\x89PNG\r\n\x1a\n";
  std::ofstream(dir / "frame_0002.png").close();  // empty: nothing to lose
  EXPECT_TRUE(layout_covers(frames, dir / "frame_0001.png"));
  EXPECT_TRUE(layout_covers(frames, dir / "frame_12345.png"));
  EXPECT_TRUE(layout_covers(frames, dir / "frame_0002.png"));
  std::ofstream(dir / "frame_1_notes.png") << "\x89PNG\r\n\x1a\n";
  std::ofstream(dir / "frame_0003.png") << "not a picture";
  EXPECT_FALSE(layout_covers(frames, dir / "frame_1_notes.png"));
  EXPECT_FALSE(layout_covers(frames, dir / "frame_0003.png"));
}

TEST(OutputFile, FolderOrTrailingSlashIsRefused) {
  const fs::path dir = fresh("file");
  fs::create_directories(dir / "map.png");
  std::string msg = error_of([&] { check_output_file(dir / "map.png", OutputKind::kPng); });
  EXPECT_NE(msg.find("is a folder"), std::string::npos) << msg;
  expect_one_line(msg);
  msg = error_of([&] { check_output_file((dir / "pano.png").string() + "/", OutputKind::kPng); });
  EXPECT_NE(msg.find("ends in '/'"), std::string::npos) << msg;
}

TEST(OutputFile, ExistingFileAndMissingParentAreFine) {
  const fs::path dir = fresh("file_ok");
  std::ofstream(dir / "old.json") << "{\n \"sr\": 1\n}\n";
  EXPECT_NO_THROW(check_output_file(dir / "old.json", OutputKind::kJson));
  EXPECT_NO_THROW(check_output_file(dir / "new" / "deeper" / "m.json", OutputKind::kJson));
  EXPECT_FALSE(fs::exists(dir / "new"));
  touch(dir / "plain");
  const std::string msg = error_of([&] { check_output_file(dir / "plain" / "m.json", OutputKind::kJson); });
  EXPECT_NE(msg.find("is a file"), std::string::npos) << msg;
}

// An existing file is replaced only when it is of the kind the command writes there: a user's
// notes given as `episodes --out` were silently replaced (found by a hostile-input sweep).
TEST(OutputFile, AnExistingFileOfAnotherKindIsRefused) {
  const fs::path dir = fresh("kinds");
  std::ofstream(dir / "notes.txt") << "my notes";
  for (OutputKind k : {OutputKind::kPng, OutputKind::kJson, OutputKind::kMp4, OutputKind::kDot, OutputKind::kWeights}) {
    const std::string msg = error_of([&] { check_output_file(dir / "notes.txt", k); });
    EXPECT_NE(msg.find("exists and is not a"), std::string::npos) << msg;
    EXPECT_NE(msg.find("remove it or choose another path"), std::string::npos) << msg;
    expect_one_line(msg);
  }
  std::ofstream(dir / "p.png") << "\x89PNG\r\n\x1a\n....";
  std::ofstream(dir / "v.mp4") << std::string("\0\0\0\x20" "ftypisom\0\0\x02\0" "isomiso2avc1mp41", 32) << "....";
  std::ofstream(dir / "g.dot") << "graph scene {\n}";
  std::ofstream(dir / "w.tnw") << "TOPONAVW....";
  std::ofstream(dir / "e.json") << "[\n {\n  \"scan\": \"b\"\n }\n]\n";
  std::ofstream(dir / "r.json") << "{\n  \"samples\": 3\n}\n";  // eval-predictor's two-space indents
  EXPECT_NO_THROW(check_output_file(dir / "p.png", OutputKind::kPng));
  EXPECT_NO_THROW(check_output_file(dir / "v.mp4", OutputKind::kMp4));
  EXPECT_NO_THROW(check_output_file(dir / "g.dot", OutputKind::kDot));
  EXPECT_NO_THROW(check_output_file(dir / "w.tnw", OutputKind::kWeights));
  EXPECT_NO_THROW(check_output_file(dir / "e.json", OutputKind::kJson));
  EXPECT_NO_THROW(check_output_file(dir / "r.json", OutputKind::kJson));
  EXPECT_ANY_THROW(check_output_file(dir / "p.png", OutputKind::kJson));
  std::ofstream(dir / "empty.json").close();  // e.g. made by mktemp: nothing to lose
  EXPECT_NO_THROW(check_output_file(dir / "empty.json", OutputKind::kPng));
  std::ifstream notes(dir / "notes.txt");
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(notes), {}), "my notes");
}

// A file of the right kind that another program wrote is refused too, judged by what toponav
// never writes: a PNG's metadata chunks, JSON laid out otherwise, a DOT graph not export's.
TEST(OutputFile, AFileOfTheSameKindThatToponavDidNotWriteIsRefused) {
  const fs::path dir = fresh("same_kind");
  auto chunk = [](const std::string& type, const std::string& data) {
    const uint32_t n = static_cast<uint32_t>(data.size());
    std::string c = {static_cast<char>(n >> 24), static_cast<char>(n >> 16), static_cast<char>(n >> 8), static_cast<char>(n)};
    return c + type + data + std::string(4, '\0');  // the CRC is not checked
  };
  const std::string sig = "\x89PNG\r\n\x1a\n", ihdr = chunk("IHDR", std::string(13, '\1'));
  std::ofstream(dir / "ours.png") << sig << ihdr << chunk("IDAT", "xyz") << chunk("IEND", "");
  std::ofstream(dir / "photo.png") << sig << ihdr << chunk("pHYs", std::string(9, '\0')) << chunk("IDAT", "xyz")
                                   << chunk("tEXt", std::string("Software\0GIMP", 13)) << chunk("IEND", "");
  EXPECT_NO_THROW(check_output_file(dir / "ours.png", OutputKind::kPng));
  std::string msg = error_of([&] { check_output_file(dir / "photo.png", OutputKind::kPng); });
  EXPECT_NE(msg.find("photo.png: exists and is a PNG image holding a 'pHYs' chunk, which toponav never writes"),
            std::string::npos) << msg;
  expect_one_line(msg);
  for (const char* json : {"{\"a\": 1}", "{\n    \"a\": 1\n}", "{\n\t\"a\": 1\n}", " {\n \"a\": 1\n}"}) {
    std::ofstream(dir / "mine.json") << json;
    msg = error_of([&] { check_output_file(dir / "mine.json", OutputKind::kJson); });
    EXPECT_NE(msg.find("is a JSON file not laid out as toponav writes one"), std::string::npos) << json << ": " << msg;
  }
  std::ofstream(dir / "mine.dot") << "digraph G {\n a -> b;\n}\n";
  msg = error_of([&] { check_output_file(dir / "mine.dot", OutputKind::kDot); });
  EXPECT_NE(msg.find("is not a DOT graph toponav writes"), std::string::npos) << msg;
  // a phone's video: an MP4, but not of toponav's muxer
  std::ofstream(dir / "holiday.mp4") << std::string("\0\0\0\x18" "ftypmp42\0\0\0\0" "mp42isom", 24) << "....";
  msg = error_of([&] { check_output_file(dir / "holiday.mp4", OutputKind::kMp4); });
  EXPECT_NE(msg.find("holiday.mp4: exists and is an MP4 video that toponav's encoder did not write (no \"written by toponav\" comment)"),
            std::string::npos) << msg;
  expect_one_line(msg);
  // another muxer's 'ftyp' (a later FFmpeg's, say) with toponav's comment in 'moov', after an
  // 'mdat' of 64-bit size: toponav's; the same 'moov' without the comment, or the comment in
  // 'mdat' (a frame's bytes): not
  auto box = [](const std::string& type, const std::string& body) {
    const uint32_t n = static_cast<uint32_t>(8 + body.size());
    return std::string{static_cast<char>(n >> 24), static_cast<char>(n >> 16), static_cast<char>(n >> 8), static_cast<char>(n)} +
           type + body;
  };
  auto large_mdat = [](const std::string& body) {
    const uint64_t n = 16 + body.size();
    std::string b = std::string("\0\0\0\x01", 4) + "mdat";
    for (int i = 7; i >= 0; --i) b += static_cast<char>(n >> (8 * i));
    return b + body;
  };
  const std::string ftyp = box("ftyp", std::string("isom\0\0\x03\0" "isomiso2avc1mp41iso6", 28));
  const std::string udta = box("udta", box("meta", std::string(4, '\0') + box("ilst", box("\xa9" "cmt", "written by toponav"))));
  std::ofstream(dir / "later.mp4", std::ios::binary) << ftyp << large_mdat(std::string(1000, 'x')) << box("moov", box("mvhd", std::string(100, '\0')) + udta);
  EXPECT_NO_THROW(check_output_file(dir / "later.mp4", OutputKind::kMp4));
  std::ofstream(dir / "other.mp4", std::ios::binary) << ftyp << large_mdat("written by toponav") << box("moov", box("mvhd", std::string(100, '\0')));
  EXPECT_ANY_THROW(check_output_file(dir / "other.mp4", OutputKind::kMp4));
  std::ofstream(dir / "cut.mp4", std::ios::binary) << ftyp << box("moov", udta).substr(0, 20);  // truncated
  EXPECT_ANY_THROW(check_output_file(dir / "cut.mp4", OutputKind::kMp4));
}

// Checked before any work: an output that is a FIFO, a device or a link to nothing is refused,
// --force or not (force replaces the user's files and folders, never what is not a file); a
// link to a folder is checked, and returned, as the folder it names.
TEST(OutputFile, SpecialFilesAreRefusedAndLinksFollowed) {
  const fs::path dir = fresh("special");
  ASSERT_EQ(::mkfifo((dir / "pipe").c_str(), 0666), 0);
  expect_one_line(error_of([&] { check_output_file(dir / "pipe", OutputKind::kPng); }));
  EXPECT_NE(error_of([&] { check_output_file(dir / "pipe", OutputKind::kPng); }).find("FIFO"), std::string::npos);
  EXPECT_NE(error_of([&] { check_output_file("/dev/null", OutputKind::kPng); }).find("device"), std::string::npos);
  std::ofstream(dir / "t.json") << "{}";
  fs::create_symlink("t.json", dir / "l.json");
  EXPECT_NO_THROW(check_output_file(dir / "l.json", OutputKind::kJson));
  fs::create_symlink("none.txt", dir / "d.txt");
  EXPECT_NE(error_of([&] { check_output_file(dir / "d.txt", OutputKind::kJson); }).find("symbolic link to nothing"), std::string::npos);
  fs::create_directories(dir / "real");
  touch(dir / "real" / "notes.txt");
  fs::create_directory_symlink("real", dir / "out");
  EXPECT_NE(error_of([&] { check_output_folder(dir / "out", kEvalLayout, false); }).find("notes.txt"), std::string::npos);
  EXPECT_EQ(check_output_folder(dir / "out", kEvalLayout, true), fs::canonical(dir / "real"));
  for (bool force : {false, true})
    EXPECT_NE(error_of([&] { check_output_folder(dir / "pipe", kEvalLayout, force); }).find("FIFO"), std::string::npos);
}

// Two runs never mix in one output: while a command holds an output's lock (taken when it checks
// the output, inside main's OutputClaims), another process checking the same output or reading a
// file in it is refused. Here "another process" is this test holding the lock file itself, as a
// running toponav would; the lock file is gone when the claims end.
TEST(OutputClaims, AnOutputLockedByAnotherRunIsRefusedToWritersAndReaders) {
  const fs::path dir = fresh("locks");
  fs::create_directories(dir / "busy");
  std::ofstream(dir / "busy" / "outcomes.json") << "[]";
  const fs::path lock_file = dir / ".busy.tmp-lock";
  const int held = ::open(lock_file.c_str(), O_RDWR | O_CREAT, 0644);
  ASSERT_GE(held, 0);
  ASSERT_EQ(::flock(held, LOCK_EX | LOCK_NB), 0);
  ASSERT_EQ(::write(held, "4242", 4), 4);
  {
    const OutputClaims claims;
    std::string msg = error_of([&] { check_output_folder(dir / "busy", OutputLayout{}, true); });
    EXPECT_NE(msg.find((dir / "busy").string() + ": another toponav (pid 4242) is writing it now"), std::string::npos) << msg;
    expect_one_line(msg);
    msg = error_of([&] { refuse_reading_an_output(dir / "busy" / "outcomes.json"); });
    EXPECT_NE(msg.find("outcomes.json: lies in " + fs::weakly_canonical(dir / "busy").string() +
                       ", which is being written by another toponav (pid 4242) now"),
              std::string::npos) << msg;
    // an output of its own: locked by this command, so another run is refused in turn
    check_output_folder(dir / "mine", OutputLayout{}, false);
    const int other = ::open((dir / ".mine.tmp-lock").c_str(), O_RDWR);
    ASSERT_GE(other, 0);
    EXPECT_NE(::flock(other, LOCK_EX | LOCK_NB), 0);
    ::close(other);
    EXPECT_NO_THROW(check_output_folder(dir / "mine", OutputLayout{}, false)) << "claimed twice by one command";
  }
  EXPECT_FALSE(fs::exists(dir / ".mine.tmp-lock")) << "released and removed at the end of the command";
  ::close(held);  // the other run ends (a killed one's lock is released by the kernel alike)
  {
    const OutputClaims claims;
    EXPECT_NO_THROW(refuse_reading_an_output(dir / "busy" / "outcomes.json"));
    EXPECT_NO_THROW(check_output_folder(dir / "busy", OutputLayout{}, true));
    allow_reading_output(dir / "busy");  // as eval --resume reads the run it continues
    EXPECT_NO_THROW(refuse_reading_an_output(dir / "busy" / "outcomes.json")) << "its own output's lock is not another run's";
  }
  EXPECT_FALSE(fs::exists(lock_file));
}

// The other two orders: a run that replaces an output another run is still reading (render of a
// results folder that a new eval then replaced, traces and all) is refused, and so is a run that
// replaces a folder inside which another run writes its own output.
TEST(OutputClaims, ReplacingWhatAnotherRunReadsOrWritesInsideIsRefused) {
  const fs::path dir = fresh("lock_readers");
  fs::create_directories(dir / "run" / "traces");
  std::ofstream(dir / "run" / "traces" / "0_0.json") << "{}";
  // another run reading a trace: its shared lock on the folder of what it read
  const int reader = ::open((dir / "run" / "traces").c_str(), O_RDONLY | O_DIRECTORY);
  ASSERT_GE(reader, 0);
  ASSERT_EQ(::flock(reader, LOCK_SH | LOCK_NB), 0);
  {
    const OutputClaims claims;
    const std::string msg = error_of([&] { check_output_folder(dir / "run", OutputLayout{}, true); });
    // (the reader's pid comes from /proc/locks; this process's own is not named)
    EXPECT_NE(msg.find((dir / "run").string() + ": another toponav is reading " +
                       fs::weakly_canonical(dir / "run" / "traces").string() + " now; wait for that run to end"),
              std::string::npos) << msg;
    expect_one_line(msg);
  }
  {
    // readers share the folder: this command's read takes its own shared lock beside the other's,
    // which still holds the folder after the other reader has gone
    const OutputClaims claims;
    refuse_reading_an_output(dir / "run" / "traces" / "0_0.json");
    ::close(reader);
    const int probe = ::open((dir / "run" / "traces").c_str(), O_RDONLY | O_DIRECTORY);
    EXPECT_NE(::flock(probe, LOCK_EX | LOCK_NB), 0) << "this command's reader lock beside the other's";
    ::close(probe);
  }
  {
    // a reader in another process is named by its pid
    int ready[2], done[2];
    ASSERT_EQ(::pipe(ready), 0);
    ASSERT_EQ(::pipe(done), 0);
    const pid_t child = ::fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      const int fd = ::open((dir / "run").c_str(), O_RDONLY | O_DIRECTORY);
      const char ok = fd >= 0 && ::flock(fd, LOCK_SH | LOCK_NB) == 0 ? 'y' : 'n';
      char c;
      if (::write(ready[1], &ok, 1) != 1 || ::read(done[0], &c, 1) < 0) ::_exit(1);
      ::_exit(0);
    }
    char ok = 0;
    ASSERT_EQ(::read(ready[0], &ok, 1), 1);
    EXPECT_EQ(ok, 'y');
    {
      const OutputClaims claims;
      const std::string msg = error_of([&] { check_output_folder(dir / "run", OutputLayout{}, true); });
      EXPECT_NE(msg.find((dir / "run").string() + ": another toponav (pid " + std::to_string(child) + ") is reading it now"),
                std::string::npos) << msg;
    }
    ASSERT_EQ(::write(done[1], "x", 1), 1);
    int status = 0;
    ::waitpid(child, &status, 0);
    for (int fd : {ready[0], ready[1], done[0], done[1]}) ::close(fd);
  }
  {
    const OutputClaims claims;
    refuse_reading_an_output(dir / "run" / "traces" / "0_0.json");  // this command read it: its own lock does not refuse it
    const int writer = ::open((dir / "run" / "traces").c_str(), O_RDONLY | O_DIRECTORY);
    EXPECT_NE(::flock(writer, LOCK_EX | LOCK_NB), 0) << "a reader's lock is held for the command";
    ::close(writer);
    EXPECT_NO_THROW(check_output_folder(dir / "run", OutputLayout{}, true));
  }
  const int after = ::open((dir / "run" / "traces").c_str(), O_RDONLY | O_DIRECTORY);
  EXPECT_EQ(::flock(after, LOCK_EX | LOCK_NB), 0) << "released at the end of the command";
  ::close(after);
  // another run writing an output inside the folder this one replaces
  const int held = ::open((dir / "run" / "traces" / ".m.json.tmp-lock").c_str(), O_RDWR | O_CREAT, 0644);
  ASSERT_GE(held, 0);
  ASSERT_EQ(::flock(held, LOCK_EX | LOCK_NB), 0);
  ASSERT_EQ(::write(held, "4242", 4), 4);
  {
    const OutputClaims claims;
    const std::string msg = error_of([&] { check_output_folder(dir / "run", OutputLayout{}, true); });
    EXPECT_NE(msg.find((dir / "run").string() + ": holds " + (fs::weakly_canonical(dir / "run" / "traces") / "m.json").string() +
                       ", which another toponav (pid 4242) is writing now"),
              std::string::npos) << msg;
  }
  ::close(held);
  {
    const OutputClaims claims;
    EXPECT_NO_THROW(check_output_folder(dir / "run", OutputLayout{}, true)) << "a lock file nobody holds binds nothing";
  }
}

// An output name of 246-255 bytes (legal) gave a lock name past 255 bytes, which no filesystem
// takes: the output went unlocked, and two runs onto it overwrote each other, both exit 0.
TEST(OutputClaims, AnOutputOfTheLongestNameIsLockedToo) {
  const fs::path dir = fresh("lock_long");
  for (const size_t length : {245u, 248u, 255u}) {
    const fs::path out = dir / std::string(length, 'q');
    const OutputClaims claims;
    check_output_folder(out, OutputLayout{}, false);
    StagingDir staging(out);
    std::vector<fs::path> locks;
    for (const auto& e : fs::directory_iterator(dir))
      if (e.path().filename().string().find(".tmp-lock") != std::string::npos) locks.push_back(e.path());
    ASSERT_EQ(locks.size(), 1u) << length;
    EXPECT_LE(locks[0].filename().string().size(), 255u);
    EXPECT_TRUE(is_temp_name(locks[0].filename().string()));
    const int other = ::open(locks[0].c_str(), O_RDONLY);
    ASSERT_GE(other, 0);
    EXPECT_NE(::flock(other, LOCK_EX | LOCK_NB), 0) << "locked by this command: " << length;
    ::close(other);
  }
  // two long names sharing their first 240 bytes have locks of their own
  const std::string stem(240, 'r');
  const OutputClaims claims;
  check_output_folder(dir / (stem + std::string(12, 'a')), OutputLayout{}, false);
  StagingDir a(dir / (stem + std::string(12, 'a')));
  check_output_folder(dir / (stem + std::string(12, 'b')), OutputLayout{}, false);
  StagingDir b(dir / (stem + std::string(12, 'b')));
  size_t n = 0;
  for (const auto& e : fs::directory_iterator(dir)) n += e.path().filename().string().find(".tmp-lock") != std::string::npos;
  EXPECT_EQ(n, 2u);
}

// The lock's edges: an output inside one another run writes is refused too; an output whose folder
// is still to be made is locked once it is made (StagingDir); a link or a FIFO at the lock's path
// is neither followed nor waited on.
TEST(OutputClaims, NestedOutputsLaterFoldersLinksAndFifos) {
  const fs::path dir = fresh("lock_edges");
  fs::create_directories(dir / "busy");
  const int held = ::open((dir / ".busy.tmp-lock").c_str(), O_RDWR | O_CREAT, 0644);
  ASSERT_GE(held, 0);
  ASSERT_EQ(::flock(held, LOCK_EX | LOCK_NB), 0);
  {
    const OutputClaims claims;
    const std::string msg = error_of([&] { check_output_folder(dir / "busy" / "sub", OutputLayout{}, false); });
    EXPECT_NE(msg.find("sub: lies in " + fs::weakly_canonical(dir / "busy").string() + ", which is being written by another toponav"),
              std::string::npos) << msg;
    // a folder still to be made: no lock file yet, then the lock once StagingDir makes the folder
    check_output_folder(dir / "new" / "out", OutputLayout{}, false);
    EXPECT_FALSE(fs::exists(dir / "new"));
    {
      StagingDir staging(dir / "new" / "out");
      ASSERT_TRUE(fs::exists(dir / "new" / ".out.tmp-lock"));
      const int other = ::open((dir / "new" / ".out.tmp-lock").c_str(), O_RDONLY);
      EXPECT_NE(::flock(other, LOCK_EX | LOCK_NB), 0) << "locked by this command";
      ::close(other);
    }
    // a link and a FIFO where a lock file would be: the link's target is left alone, the FIFO not waited on
    std::ofstream(dir / "target.txt") << "keep";
    fs::create_symlink(dir / "target.txt", dir / ".linked.tmp-lock");
    ASSERT_EQ(::mkfifo((dir / ".piped.tmp-lock").c_str(), 0644), 0);
    fs::create_directories(dir / "piped");
    std::ofstream(dir / "piped" / "in.json") << "[]";
    EXPECT_NO_THROW(check_output_folder(dir / "linked", OutputLayout{}, false));
    // a file of the lock's name that toponav did not write (it holds no pid) is neither truncated nor removed
    std::ofstream(dir / ".notes.tmp-lock") << "my notes";
    EXPECT_NO_THROW(check_output_folder(dir / "notes", OutputLayout{}, false));
    EXPECT_NO_THROW(refuse_reading_an_output(dir / "piped" / "in.json"));
  }
  std::ifstream target(dir / "target.txt");
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(target), {}), "keep");
  EXPECT_FALSE(fs::exists(dir / "new" / ".out.tmp-lock"));
  std::ifstream notes(dir / ".notes.tmp-lock");
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(notes), {}), "my notes");
  ::close(held);
}
