#pragma once
// A hand-built step of a toy episode for the panel tests: a graph-only building, three mapped
// rooms (kitchen, hallway, living room), two imagined rooms, three candidates (one masked) and a
// masked STOP, plus an episode list for the browser. No agent runs: the panels only read records.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <memory>
#include <numbers>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>

#include "app/debugger/headless_renderer.h"
#include "engine/perception.h"
#include "engine/trace.h"
#include "tests/engine/toy_building.h"
#include "ui/debugger_frame.h"
#include "ui/palette.h"
#include "ui/top_down_map.h"

namespace toponav::test {

inline engine::ClassDistribution mix(char a, double pa, char b) {
  engine::ClassDistribution d = engine::one_hot(a);
  const engine::ClassDistribution e = engine::one_hot(b);
  for (size_t i = 0; i < d.size(); ++i) d[i] = pa * d[i] + (1 - pa) * e[i];
  return d;
}

struct UiFixture {
  std::shared_ptr<const sim::Building> building;
  engine::Trace trace;
  ui::TopDownMap map;
  ui::EpisodeList list;

  UiFixture() {
    // rooms along x: kitchen (vp0, vp1), hallway (vp2, vp3), living room (vp4, vp5)
    building = toy_building({{0, 0, 0, 'k'}, {1.5, 0, 0, 'k'}, {3, 0, 1, 'h'}, {4.5, 0, 1, 'h'}, {6, 0, 2, 'l'}, {7.5, 0, 2, 'l'}},
                            {{0, 1}, {1, 2}, {2, 3}, {3, 4}, {4, 5}}, "toy");
    trace.buildings_root = "/nonexistent";
    trace.building = "toy";
    trace.instr_id = "e0_0";
    trace.instruction = "Walk down the hallway into the living room";
    trace.episode.scan = "toy";
    trace.episode.path_id = "e0";
    trace.episode.goal_region_label = 'l';
    trace.episode.path = {"vp1", "vp2", "vp3", "vp4"};
    trace.agent = "G*,P*,M";
    trace.top_k = 3;
    trace.view_evidence = 0.25;  // the panel draws what a record holds (a learned run's views, below)
    for (int k = 0; k < 3; ++k) trace.steps.push_back(step(k));
    ui::TopDownMapConfig mc;
    mc.floor = ui::floor_levels(*building).ids.front();
    mc.legend = false;
    map = ui::draw_top_down_map(*building, mc);
    engine::Outcome a, b, c;
    a.instr_id = "e0_0", a.success = true, a.goal = 'l', a.stop_type = 'l', a.steps = 3;
    b.instr_id = "e1_0", b.goal = 'k', b.stop_type = 'h', b.steps = 5, b.tags = {"wrong_room_stop"};
    c.instr_id = "e2_0", c.goal = 'b', c.stop_type = 'a', c.steps = 15, c.tags = {"timeout", "loop"};
    list.outcomes = {a, b, c};
    list.metrics = engine::aggregate(list.outcomes);
  }

  /// Step k at vp(k+1); step 1 is the one the pixel tests look at.
  engine::StepRecord step(int k) const {
    engine::StepRecord r;
    r.step = k;
    r.viewpoint = "vp" + std::to_string(k + 1);
    r.viewpoint_index = k + 1;
    r.position = building->nav.viewpoints[static_cast<size_t>(k + 1)].position;
    r.heading = std::numbers::pi / 2;  // looking along +x, down the row of rooms
    r.perception = mix('h', 0.7, 'k');
    r.view_evidence = mix('h', 0.9, 'e');
    r.new_camera = true;
    const char codes[] = {'k', 'h', 'l'};
    for (int c = 0; c <= k + 1; ++c) {
      const int vp = c;
      const int room = std::min(2, vp / 2);
      r.graph.add_camera(vp, "vp" + std::to_string(vp), building->nav.viewpoints[static_cast<size_t>(vp)].position,
                         mix(codes[room], 0.8, 'h'), room < static_cast<int>(r.graph.rooms.size()) ? room : -1, c);
      if (c > 0) r.graph.connect(c - 1, c);
    }
    // step 1 must show three rooms: add the living room's camera too
    if (k >= 1 && r.graph.rooms.size() < 3) {
      const int id = r.graph.add_camera(4, "vp4", building->nav.viewpoints[4].position, mix('l', 0.9, 'd'), -1, k);
      r.graph.connect(id - 1, id);
    }
    r.camera = k + 1;
    r.room = r.graph.cameras[static_cast<size_t>(r.camera)].room;
    r.same_room = {{0, 0.12}, {1, 0.81}};
    r.room_scores = {{1, 0.74}, {0, 0.05}};  // what the join rule compared: room 1 wins
    r.prediction.source = "oracle";
    r.prediction.nodes = {{mix('h', 0.6, 'e'), 1}, {mix('l', 0.7, 'f'), 2}};
    r.prediction.edge_probs = {{}, {0.9}, {0.2, 0.8}};
    auto cand = [&](const std::string& vp, double rel, double prob, bool masked, const std::string& rule) {
      engine::CandidateRecord c;
      c.viewpoint = vp;
      c.rel_heading = rel;
      c.heading = r.heading + rel;
      c.prob = prob;
      c.logit = std::log(std::max(1e-6, prob));
      c.masked = masked;
      c.mask_rule = rule;
      c.distance = 1.5;
      return c;
    };
    r.candidates = {cand("vp" + std::to_string(k + 2), 0.0, 0.7, false, ""),
                    cand("vp" + std::to_string(k), -std::numbers::pi * 0.95, 0.0, true, "M: visited"),
                    cand("vpX", std::numbers::pi / 3, 0.3, false, "")};
    r.stop_masked = true;
    r.stop_mask_rule = "P: goal not in top-3";
    r.chosen = 0;
    r.teacher = r.candidates[0].viewpoint;
    r.truth.type = codes[std::min(2, (k + 1) / 2)];
    r.truth.distance_to_goal = 4.5 - 1.5 * k;
    r.truth.region = std::min(2, (k + 1) / 2);
    r.truth.next_region = 2;
    return r;
  }

  /// A synthetic panorama: flat grey with a few coloured stripes (the real renderer is tested in sim/).
  static cv::Mat panorama() {
    cv::Mat img(256, 512, CV_8UC3, cv::Scalar(120, 120, 120));
    cv::rectangle(img, {0, 160}, {511, 255}, cv::Scalar(90, 100, 110), cv::FILLED);
    cv::rectangle(img, {40, 60}, {90, 150}, cv::Scalar(60, 160, 200), cv::FILLED);
    cv::rectangle(img, {300, 70}, {340, 160}, cv::Scalar(200, 120, 80), cv::FILLED);
    return img;
  }
};

/// Mean and max absolute difference over all channels.
inline std::pair<double, int> image_diff(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat d;
  cv::absdiff(a, b, d);
  double mx = 0;
  cv::minMaxLoc(d.reshape(1), nullptr, &mx);
  const cv::Scalar m = cv::mean(d);
  return {(m[0] + m[1] + m[2]) / 3.0, static_cast<int>(mx)};
}

/// This test's own folder under the build tree (ctest runs tests as parallel processes, so no two
/// tests may share one): TOPONAV_TEST_OUTPUT/ui/<Suite>.<Name>.
inline std::filesystem::path test_output_dir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::string name = info ? std::string(info->test_suite_name()) + "." + info->name() : "no_test";
  const std::filesystem::path p = std::filesystem::path(TOPONAV_TEST_OUTPUT) / "ui" / name;
  std::filesystem::create_directories(p);
  return p;
}

}  // namespace toponav::test
