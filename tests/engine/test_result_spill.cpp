// The results a run spills to disk while it goes on (engine/result_spill.h), and the results
// files written from them (engine/eval_run.h): the same bytes as from entries held in memory.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <thread>

#include "engine/eval_run.h"
#include "engine/result_spill.h"
#include "sim/error.h"

using namespace toponav;
using namespace toponav::engine;
namespace fs = std::filesystem;

namespace {

fs::path scratch(const std::string& name) {
  const fs::path d = fs::path(TOPONAV_TEST_OUTPUT) / ("spill_" + std::to_string(::getpid())) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

FinishedEntry entry(int i) {
  FinishedEntry f;
  f.result.instr_id = std::to_string(i) + "_0";
  for (int k = 0; k <= i % 4; ++k)
    f.result.trajectory.push_back({"vp" + std::string(static_cast<size_t>(k + 1) * 7, 'a' + static_cast<char>(k)),
                                   0.1 * i + std::nextafter(1.0, 2.0) * k, k == 2 ? -0.0 : 1e-300 * i});
  f.result.object_goal = i % 3 == 0;
  if (i % 6 == 0) f.result.pred_obj_id = i == 0 ? 0 : -i;  // negative ids survive too
  f.outcome.instr_id = f.result.instr_id;
  f.outcome.success = i % 2 == 0;
  f.outcome.path_length = 1.5 * i;
  f.outcome.steps = i % 4;
  f.outcome.goal = 'k';
  f.outcome.stop_type = i % 2 ? 'b' : 'k';
  if (i % 2) f.outcome.tags = {"wrong_room_stop"};
  if (i % 5) f.next_room_accuracy = 12.5 * (i % 5);
  return f;
}

std::string bytes(const fs::path& f) {
  std::ifstream in(f, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

void expect_same(const ResultEntry& a, const ResultEntry& b) {
  EXPECT_EQ(a.instr_id, b.instr_id);
  EXPECT_EQ(a.object_goal, b.object_goal);
  EXPECT_EQ(a.pred_obj_id, b.pred_obj_id);
  ASSERT_EQ(a.trajectory.size(), b.trajectory.size());
  for (size_t k = 0; k < a.trajectory.size(); ++k) {
    EXPECT_EQ(a.trajectory[k].viewpoint, b.trajectory[k].viewpoint);
    EXPECT_EQ(std::signbit(a.trajectory[k].elevation), std::signbit(b.trajectory[k].elevation));
    EXPECT_EQ(a.trajectory[k].heading, b.trajectory[k].heading);  // bit for bit, not approximately
    EXPECT_EQ(a.trajectory[k].elevation, b.trajectory[k].elevation);
  }
}

}  // namespace

TEST(ResultSpill, EntriesPutInAnyOrderFromTwoThreadsReadBackExactly) {
  const fs::path file = scratch("roundtrip") / "results.spill";
  constexpr int kN = 200;
  {
    ResultSpill spill(file, kN);
    auto put = [&](int parity) {
      for (int i = kN - 1 - parity; i >= 0; i -= 2) spill.put(static_cast<size_t>(i), entry(i).result);
    };
    std::thread other(put, 1);
    put(0);
    other.join();
    for (int i = 0; i < kN; ++i) expect_same(spill.get(static_cast<size_t>(i)), entry(i).result);
    EXPECT_TRUE(fs::exists(file));
  }
  EXPECT_FALSE(fs::exists(file)) << "the destructor removes the run's scratch";
}

TEST(ResultSpill, ASlotIsStoredOnceAndAnEmptyOneIsAnError) {
  ResultSpill spill(scratch("once") / "results.spill", 3);
  spill.put(1, entry(1).result);
  EXPECT_THROW(spill.put(1, entry(1).result), sim::Error);
  EXPECT_THROW(spill.put(3, entry(3).result), sim::Error);  // beyond the slots
  EXPECT_THROW(spill.get(0), sim::Error);  // never put
  spill.remove();
  EXPECT_FALSE(fs::exists(spill.file()));
  EXPECT_THROW(spill.put(2, entry(2).result), sim::Error);  // removed: nothing more is written
}

TEST(ResultSpill, AFolderThatCannotHoldItIsAnErrorNamingTheFile) {
  const fs::path file = scratch("missing") / "no_such_folder" / "results.spill";
  try {
    ResultSpill spill(file, 1);
    FAIL() << "expected an error";
  } catch (const sim::Error& e) {
    EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos) << e.what();
  }
}

TEST(ResultSpill, FilesWrittenFromTheSpillAreTheBytesOfEntriesHeldInMemory) {
  std::vector<FinishedEntry> held;
  for (int i = 0; i < 37; ++i) held.push_back(entry(i));
  const fs::path a = scratch("held"), b = scratch("spilled");
  const std::map<std::string, std::string> slots{{"agent", "G,P,M"}};
  const Metrics ma = write_entry_files(a, held, slots);

  ResultSpill spill(b / "results.spill", held.size());
  std::vector<Outcome> outcomes;
  std::vector<std::optional<double>> hindsight;
  for (size_t i = held.size(); i-- > 0;) spill.put(i, held[i].result);  // last first, as threads may finish
  for (const FinishedEntry& f : held) outcomes.push_back(f.outcome), hindsight.push_back(f.next_room_accuracy);
  const Metrics mb = write_entry_files(b, outcomes, hindsight, [&](size_t i) { return spill.get(i); }, slots);
  spill.remove();

  EXPECT_EQ(ma.sr, mb.sr);
  for (const char* f : {"results.json", "outcomes.json", "metrics.json", "outcomes.csv", "metrics.csv"})
    EXPECT_EQ(bytes(a / f), bytes(b / f)) << f;
  EXPECT_FALSE(fs::exists(b / "results.spill"));
  // a result that is not its outcome's entry is a bug, never a silently shifted file
  EXPECT_THROW(write_entry_files(scratch("shifted"), outcomes, hindsight,
                                 [&](size_t i) { return held[(i + 1) % held.size()].result; }, slots),
               std::logic_error);
}
