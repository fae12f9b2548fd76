// Traces: round trip and one-line errors.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "sim/error.h"
#include "engine/agent.h"
#include "engine/geodesic.h"
#include "engine/trace.h"
#include "sim/procgen/generator.h"
#include "tests/sim/furniture_fixture.h"

using namespace toponav;
using namespace toponav::engine;
namespace fs = std::filesystem;

namespace {

Trace sample_trace() {
  auto b = std::make_shared<const sim::Building>(sim::generate_building("test", 8, 0, toponav::test::fixture_furniture()));
  Episode e;
  e.scan = b->id;
  e.path_id = "t1";
  e.instructions = {"go to the kitchen"};
  e.goal_region_label = 'k';
  int start = 0;
  while (b->nav.viewpoints[start].region_code == 'k') ++start;
  for (int v : shortest_path(b->nav, start, viewpoints_of_type(b->nav, 'k'))) e.path.push_back(b->nav.viewpoints[v].id);
  if (e.path.empty()) e.path.push_back(b->nav.viewpoints[start].id);
  AgentConfig c;
  c.spec = AgentSpec::parse("G,P~,M");
  const AgentModules m = AgentModules::resolve(c.spec, make_type_markov_predictor(TypeMarkovTable{}));
  const sim::Simulator w(b, agent_simulator_config(c.spec, m));
  Agent a(w, GroundTruth::of(w), e, 0, c, m);
  Trace t;
  t.buildings_root = "/somewhere/buildings";
  t.building = b->id;
  t.instr_id = a.instr_id();
  t.instruction = e.instructions[0];
  t.episode = e;
  t.agent = c.spec.str();
  t.slots = m.slot_names(c.spec);
  while (!a.done()) t.steps.push_back(a.step());
  for (int v : a.trajectory()) t.trajectory.push_back(b->nav.viewpoints[v].id);
  t.stopped = a.stopped();
  t.view_evidence = 0.5;  // not the absent field's 0, so the round trip can tell
  return t;
}

fs::path scratch(const std::string& name) {
  const fs::path p = fs::path(TOPONAV_TEST_OUTPUT) / "trace" / name;
  fs::create_directories(p.parent_path());
  fs::remove(p);
  return p;
}

}  // namespace

TEST(Trace, RoundTrip) {
  const Trace t = sample_trace();
  ASSERT_GT(t.steps.size(), 1u);
  const fs::path f = scratch("roundtrip.json");
  save_trace(t, f);
  const Trace u = load_trace(f);
  EXPECT_EQ(trace_json(u), trace_json(t)) << "load → save reproduces the file";
  ASSERT_EQ(u.steps.size(), t.steps.size());
  for (size_t i = 0; i < t.steps.size(); ++i) {
    const StepRecord &a = t.steps[i], &b = u.steps[i];
    EXPECT_EQ(a.viewpoint, b.viewpoint);
    EXPECT_EQ(a.chosen, b.chosen);
    EXPECT_EQ(a.teacher, b.teacher);
    EXPECT_EQ(a.graph.cameras.size(), b.graph.cameras.size());
    EXPECT_EQ(a.graph.rooms.size(), b.graph.rooms.size());
    EXPECT_EQ(a.candidates.size(), b.candidates.size());
    ASSERT_EQ(a.room_scores.size(), b.room_scores.size());
    for (size_t k = 0; k < a.room_scores.size(); ++k) {
      EXPECT_EQ(a.room_scores[k].first, b.room_scores[k].first);
      EXPECT_NEAR(a.room_scores[k].second, b.room_scores[k].second, 1e-4);
    }
    for (size_t c = 0; c < a.candidates.size(); ++c) {
      EXPECT_EQ(a.candidates[c].masked, b.candidates[c].masked);
      EXPECT_EQ(a.candidates[c].mask_rule, b.candidates[c].mask_rule);
      EXPECT_NEAR(a.candidates[c].logit, b.candidates[c].logit, 1e-4 * (1 + std::abs(a.candidates[c].logit)));
    }
    for (size_t r = 0; r < a.graph.rooms.size(); ++r)
      for (size_t k = 0; k < a.graph.rooms[r].probs.size(); ++k)
        EXPECT_NEAR(a.graph.rooms[r].probs[k], b.graph.rooms[r].probs[k], 1e-4);
  }
  EXPECT_EQ(u.trajectory, t.trajectory);
  EXPECT_EQ(u.slots, t.slots);
  EXPECT_EQ(u.view_evidence, t.view_evidence);
  // a new camera after the first scores every room the graph had
  size_t scored = 0;
  for (size_t i = 1; i < t.steps.size(); ++i)
    if (t.steps[i].new_camera) {
      EXPECT_EQ(t.steps[i].room_scores.size(), t.steps[i - 1].graph.rooms.size());
      ++scored;
    }
  EXPECT_GT(scored, 0u);
}

TEST(Trace, ViewEvidenceRoundTripsAndOlderTracesReadAsThePanoramaAlone) {
  Trace t = sample_trace();
  t.view_evidence = 0.25;
  t.steps[1].view_evidence = ClassDistribution(sim::kNumRegionCodes, 1.0 / sim::kNumRegionCodes);
  const fs::path f = scratch("views.json");
  save_trace(t, f);
  const Trace u = load_trace(f);
  EXPECT_EQ(u.view_evidence, 0.25);
  ASSERT_EQ(u.steps[1].view_evidence.size(), static_cast<size_t>(sim::kNumRegionCodes));
  EXPECT_NEAR(u.steps[1].view_evidence[0], 1.0 / sim::kNumRegionCodes, 1e-4);
  EXPECT_TRUE(u.steps[0].view_evidence.empty());
  // a trace written before the field: its cameras were the panorama's alone, so a replay uses 0
  std::string text = trace_json(t);
  const auto p = text.find(",\"view_evidence\":0.25");
  ASSERT_NE(p, std::string::npos);
  text.erase(p, std::string(",\"view_evidence\":0.25").size());
  std::ofstream(f, std::ios::trunc) << text;
  EXPECT_EQ(load_trace(f).view_evidence, 0.0);
}

TEST(Trace, BadFilesAreOneLineErrors) {
  const fs::path f = scratch("bad.json");
  auto expect_error = [&](const std::string& text, const std::string& what) {
    std::ofstream(f, std::ios::trunc) << text;
    try {
      load_trace(f);
      ADD_FAILURE() << "no error for " << text.substr(0, 40);
    } catch (const sim::Error& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find(f.string()), std::string::npos) << m;
      EXPECT_NE(m.find(what), std::string::npos) << m;
      EXPECT_EQ(m.find('\n'), std::string::npos) << m;
    }
  };
  expect_error("{\"format\": \"toponav-trace\", ", "malformed JSON");
  expect_error("[1, 2]", "not a toponav trace");
  expect_error("{\"format\": \"toponav-trace\", \"version\": 9}", "unsupported trace version 9");
  expect_error("{\"format\": \"toponav-trace\", \"version\": 1, \"building\": \"x\"}", "bad trace");
  // a valid trace with a chosen action naming no candidate
  Trace t = sample_trace();
  std::string text = trace_json(t);
  const auto p = text.find("\"chosen\":");
  text.replace(p, text.find(',', p) - p, "\"chosen\":99");
  expect_error(text, "chosen names no candidate");
  text = trace_json(t);
  const auto v = text.find("\"view_evidence\":");
  ASSERT_NE(v, std::string::npos);
  text.replace(v, text.find_first_of(",}", v) - v, "\"view_evidence\":-1");
  expect_error(text, "agent.view_evidence is not a number in [0, 10]");
  text.replace(v, text.find_first_of(",}", v) - v, "\"view_evidence\":true");
  expect_error(text, "agent.view_evidence is not a number");
}
