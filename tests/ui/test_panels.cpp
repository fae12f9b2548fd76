// Every panel drawn headlessly (OSMesa) for a hand-built step, with pixel assertions and golden
// images. Regenerate the goldens after an intended change of the panels:
//   TOPONAV_UPDATE_GOLDEN=1 ./build/tests/toponav_tests --gtest_filter='UiGolden.*'
// (they land in tests/resources/ui/; actual and diff images of a failure in
// <build>/tests/test_output/ui/).
#include <gtest/gtest.h>

#include <cstdlib>
#include <opencv2/imgproc.hpp>

#include "tests/ui/ui_fixture.h"
#include "ui/action_scores_panel.h"
#include "engine/mapping_check.h"
#include "ui/draw_util.h"
#include "ui/result_plots.h"
#include "ui/episode_browser_panel.h"
#include "ui/panorama_panel.h"
#include "ui/perception_plots.h"
#include "ui/scene_graph_panel.h"

using namespace toponav;
using test::UiFixture;

namespace {

/// One renderer (OSMesa context + ImGui) and the fixture's textures for the whole suite.
struct Scene {
  app::HeadlessRenderer renderer{1280, 720};
  UiFixture fx;
  ui::Texture pano, map;
  Scene() {
    renderer.gl().upload(UiFixture::panorama(), pano);
    renderer.gl().upload(fx.map.image, map);
  }
  ui::EpisodeView view(int k) const {
    ui::EpisodeView v;
    v.trace = &fx.trace;
    v.step = k;
    v.building = fx.building.get();
    v.panorama = pano;
    v.map = &fx.map;
    v.map_texture = map;
    return v;
  }
  cv::Mat frame(const ui::EpisodeView& v, bool sidebar, ui::FrameLayout* layout = nullptr) {
    ui::UiState ui;
    ui.step = v.step;
    ui::FrameInput in;
    in.views[0] = &v;
    if (sidebar) in.list = &fx.list;
    if (layout) *layout = ui::frame_layout(in, 1280, 720);
    // ImGui sizes a window's scrollbar by the previous frame's contents: one frame first, so an
    // earlier test's longer episode list cannot show through
    renderer.render(in, ui);
    return renderer.render(in, ui).clone();
  }
};

Scene& scene() {
  static Scene s;
  return s;
}

cv::Vec3b bgr(ui::Rgb c) { return {c.b, c.g, c.r}; }

bool near(cv::Vec3b a, cv::Vec3b b, int tol = 6) {
  for (int i = 0; i < 3; ++i)
    if (std::abs(a[i] - b[i]) > tol) return false;
  return true;
}

cv::Vec3b at(const cv::Mat& img, float x, float y) { return img.at<cv::Vec3b>(static_cast<int>(y), static_cast<int>(x)); }

void expect_matches_golden(const cv::Mat& actual, const std::string& name) {
  const std::filesystem::path golden = std::filesystem::path(TOPONAV_TEST_RESOURCES) / "ui" / (name + ".png");
  if (std::getenv("TOPONAV_UPDATE_GOLDEN")) {
    std::filesystem::create_directories(golden.parent_path());
    cv::imwrite(golden.string(), actual);
    GTEST_SKIP() << "wrote " << golden;
  }
  const cv::Mat expected = cv::imread(golden.string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(expected.empty()) << "missing golden " << golden << " (TOPONAV_UPDATE_GOLDEN=1 writes it)";
  ASSERT_EQ(expected.size(), actual.size());
  const auto [mean, max] = test::image_diff(actual, expected);
  // fonts and llvmpipe are deterministic here; the slack allows another Mesa's antialiasing
  const bool ok = mean <= 0.5 && max <= 96;
  if (!ok) {
    const auto out = test::test_output_dir();
    cv::Mat diff;
    cv::absdiff(actual, expected, diff);
    cv::imwrite((out / (name + "_actual.png")).string(), actual);
    cv::imwrite((out / (name + "_diff.png")).string(), diff * 4);
  }
  EXPECT_TRUE(ok) << name << ": mean diff " << mean << " (max 0.5), max diff " << max << " (max 96); actual in "
                  << test::test_output_dir();
}

}  // namespace

TEST(UiPanorama, CandidateMarkersSitAtTheColumnOfTheirHeading) {
  ui::FrameLayout l;
  const ui::EpisodeView v = scene().view(1);
  const cv::Mat img = scene().frame(v, false, &l);
  const ui::PanelRect im = ui::panorama_image_rect(l.views[0].panorama);
  const auto& r = v.record();
  for (const auto& c : r.candidates) {
    const float x = ui::panorama_column(im, c.rel_heading), y = ui::panorama_row(im, c.elevation);
    const cv::Vec3b want = bgr(c.masked ? ui::kMasked : ui::score_color(c.prob));
    EXPECT_TRUE(near(at(img, x, y), want)) << c.viewpoint << " at column " << x;
    // and not a few marker radii to the side (the marker is where the heading says)
    EXPECT_FALSE(near(at(img, x + 3 * ui::kMarkerRadius, y), want)) << c.viewpoint;
    EXPECT_FALSE(near(at(img, x - 3 * ui::kMarkerRadius, y), want)) << c.viewpoint;
  }
  // relative heading 0 is the centre column, +π/2 three quarters across (clockwise = right)
  EXPECT_FLOAT_EQ(ui::panorama_column(im, 0.0), im.x + im.w / 2);
  EXPECT_FLOAT_EQ(ui::panorama_column(im, std::numbers::pi / 2), im.x + im.w * 0.75f);
  // the chosen candidate (0) carries the yellow ring
  const float cx = ui::panorama_column(im, r.candidates[0].rel_heading), cy = ui::panorama_row(im, 0.0);
  EXPECT_TRUE(near(at(img, cx + ui::kMarkerRadius + 5, cy), bgr(ui::kHighlight), 40));
}

TEST(UiSceneGraph, DrawsOneNodePerRoom) {
  for (int k : {0, 1}) {
    ui::FrameLayout l;
    const ui::EpisodeView v = scene().view(k);
    const cv::Mat img = scene().frame(v, false, &l);
    const auto& r = v.record();
    const ui::SceneGraphLayout g = ui::scene_graph_layout(r, l.views[0].graph);
    ASSERT_EQ(g.rooms.size(), r.graph.rooms.size());
    // pixels of any mapped room colour in the rooms' row, as connected blobs: one per room
    const ui::PanelRect panel = l.views[0].graph;
    const int y0 = static_cast<int>(g.rooms_y - g.room_radius - 1), y1 = static_cast<int>(g.rooms_y + g.room_radius + 1);
    cv::Mat mask = cv::Mat::zeros(y1 - y0, static_cast<int>(panel.w), CV_8UC1);
    for (int y = y0; y < y1; ++y)
      for (int x = 0; x < mask.cols; ++x)
        for (char code : {'k', 'h', 'l'})
          if (near(img.at<cv::Vec3b>(y, static_cast<int>(panel.x) + x), bgr(ui::region_code_color(code)), 3))
            mask.at<uint8_t>(y - y0, x) = 255;
    cv::Mat labels;
    const int blobs = cv::connectedComponents(mask, labels) - 1;
    EXPECT_EQ(blobs, static_cast<int>(r.graph.rooms.size())) << "step " << k;
    for (size_t i = 0; i < g.rooms.size(); ++i) {
      const char code = engine::argmax_code(r.graph.rooms[i].probs);
      EXPECT_TRUE(near(at(img, g.rooms[i].x + g.room_radius * 0.6f, g.rooms[i].y), bgr(ui::region_code_color(code)), 3)) << i;
    }
  }
}

TEST(UiSceneGraph, HindsightRingsTheEnteredRoomByWhetherItWasImaginedRight) {
  // step 1 enters region 1 (a hallway); step 0's first imagined node was most likely a hallway
  ui::FrameLayout l;
  ui::EpisodeView v = scene().view(1);
  const cv::Mat right = scene().frame(v, false, &l);
  const auto& r = v.record();
  const ui::SceneGraphLayout g = ui::scene_graph_layout(r, l.views[0].graph);
  const ImVec2 c = g.rooms[static_cast<size_t>(r.room)];
  const float ring = g.room_radius + 7;
  EXPECT_TRUE(near(at(right, c.x + ring, c.y), bgr(ui::kRight), 40));
  EXPECT_TRUE(near(at(right, c.x - ring, c.y), bgr(ui::kRight), 40));
  // the same step after a wrong imagination: red
  engine::Trace wrong = *v.trace;
  wrong.steps[0].prediction.nodes.front().probs = engine::one_hot('b');
  v.trace = &wrong;
  const cv::Mat red = scene().frame(v, false, &l);
  EXPECT_TRUE(near(at(red, c.x + ring, c.y), bgr(ui::kWrong), 40));
  // no entry at step 2 (same region as step 1): no ring
  const ui::EpisodeView v2 = scene().view(2);
  const cv::Mat none = scene().frame(v2, false, &l);
  const auto& r2 = v2.record();
  const ui::SceneGraphLayout g2 = ui::scene_graph_layout(r2, l.views[0].graph);
  const ImVec2 c2 = g2.rooms[static_cast<size_t>(r2.room)];
  EXPECT_FALSE(near(at(none, c2.x + g2.room_radius + 7, c2.y), bgr(ui::kRight), 40));
  EXPECT_FALSE(near(at(none, c2.x + g2.room_radius + 7, c2.y), bgr(ui::kWrong), 40));
}

TEST(UiActionScores, MaskedBarsAreDrawnAsMasked) {
  ui::FrameLayout l;
  const ui::EpisodeView v = scene().view(1);
  const cv::Mat img = scene().frame(v, false, &l);
  const auto& r = v.record();
  const auto bars = ui::action_bar_rects(l.views[0].scores, static_cast<int>(r.candidates.size()) + 1);
  auto masked_share = [&](const ui::PanelRect& b) {
    int n = 0, grey = 0;
    for (int y = static_cast<int>(b.y) + 1; y < static_cast<int>(b.y + b.h) - 1; ++y)
      for (int x = static_cast<int>(b.x) + 1; x < static_cast<int>(b.x + b.w) - 1; ++x, ++n)
        grey += near(img.at<cv::Vec3b>(y, x), bgr(ui::kMasked), 4);
    return static_cast<double>(grey) / n;
  };
  for (size_t i = 0; i <= r.candidates.size(); ++i) {
    const bool masked = i < r.candidates.size() ? r.candidates[i].masked : r.stop_masked;
    const double share = masked_share(bars[i]);
    if (masked) EXPECT_GT(share, 0.3) << "row " << i;
    else EXPECT_LT(share, 0.01) << "row " << i;
  }
  // an unmasked bar is filled to its probability in its score colour
  const ui::PanelRect& b = bars[0];
  const double p = r.candidates[0].prob;
  EXPECT_TRUE(near(at(img, b.x + b.w * static_cast<float>(p) * 0.2f, b.y + b.h / 2), bgr(ui::score_color(p)), 4));
  EXPECT_FALSE(near(at(img, b.x + b.w * static_cast<float>(p + 0.1), b.y + b.h - 2), bgr(ui::score_color(p)), 4));
}

TEST(UiBrowser, FiltersByTagAndListsFirstOnesFirst) {
  ui::EpisodeList list = scene().fx.list;
  EXPECT_EQ(ui::filter_episodes(list, "").size(), 3u);
  EXPECT_EQ(ui::filter_episodes(list, "timeout"), std::vector<int>({2}));
  list.first = {"e2_0"};
  EXPECT_EQ(ui::filter_episodes(list, ""), std::vector<int>({2, 0, 1}));
}

TEST(UiBrowser, TwoRunsShowTheirSrDifferenceAndItsInterval) {
  Scene& s = scene();
  ui::EpisodeList list = s.fx.list;
  for (const engine::Outcome& o : list.outcomes) list.compare[o.instr_id] = o;
  list.metrics_b = list.metrics;
  ui::EpisodeView v = s.view(1);
  ui::UiState ui;
  ui::FrameInput in;
  in.views[0] = &v;
  in.list = &list;
  const ui::FrameLayout l = ui::frame_layout(in, 1280, 720);
  const cv::Mat without = s.renderer.render(in, ui).clone();
  list.paired = engine::PairedSrDifference{3, 3, 50.0, 83.3, 33.3, 0.0, 66.7};
  const cv::Mat with = s.renderer.render(in, ui).clone();
  cv::imwrite((test::test_output_dir() / "browser_paired.png").string(), with);
  // the line is drawn in the browser panel, and nowhere else changes
  const cv::Rect browser(static_cast<int>(l.browser.x), static_cast<int>(l.browser.y), static_cast<int>(l.browser.w),
                         static_cast<int>(l.browser.h));
  cv::Mat d;
  cv::absdiff(with, without, d);
  cv::cvtColor(d, d, cv::COLOR_BGR2GRAY);
  EXPECT_GT(cv::countNonZero(d(browser) > 40), 100) << "no B - A line in the browser";
  EXPECT_EQ(cv::countNonZero(d > 40), cv::countNonZero(d(browser) > 40)) << "changed outside the browser";
}

TEST(UiGolden, EveryPanelWithTheBrowserSidebar) {
  expect_matches_golden(scene().frame(scene().view(1), true), "frame_sidebar");
}

TEST(UiGolden, EpisodeFrame) { expect_matches_golden(scene().frame(scene().view(2), false), "frame_episode"); }

TEST(UiGolden, GraphOnlyPlaceholderAndSideBySide) {
  ui::EpisodeView a = scene().view(0), b = scene().view(2);
  a.panorama = {};  // a graph-only building has no panorama
  a.label = "A";
  b.label = "B";
  ui::UiState ui;
  ui.step = 1;
  ui::FrameInput in;
  in.views[0] = &a;
  in.views[1] = &b;
  in.view_count = 2;
  expect_matches_golden(scene().renderer.render(in, ui), "frame_side_by_side");
}

TEST(LossCurve, DrawsTheEpochCurveWithOrWithoutPerBatchValues) {
  const cv::Mat blank = ui::draw_loss_curve({}, {}, "t");
  auto drawn = [&](const cv::Mat& m) {
    cv::Mat d;
    cv::absdiff(m, blank, d);
    cv::cvtColor(d, d, cv::COLOR_BGR2GRAY);
    return cv::countNonZero(d > 40);
  };
  const int epochs_only = drawn(ui::draw_loss_curve({}, {0.9f, 0.5f, 0.3f, 0.2f}, "t"));
  const int both = drawn(ui::draw_loss_curve({1.0f, 0.8f, 0.6f, 0.5f, 0.4f, 0.35f, 0.3f, 0.2f}, {0.9f, 0.5f, 0.3f, 0.2f}, "t"));
  EXPECT_GT(epochs_only, 1000);  // axes, grid labels and the curve: not an empty frame
  EXPECT_GT(both, epochs_only);  // the per-batch line adds pixels
}

namespace {

/// The densest step the panels meet: many rooms, five imagined rooms with every edge likely,
/// candidates a few degrees apart (their labels would stack), a teacher mark and STOP chosen —
/// in one view and in the side-by-side compare view.
engine::Trace dense_trace(const UiFixture& fx) {
  engine::Trace t = fx.trace;
  engine::StepRecord r = fx.trace.steps[2];
  const char codes[] = {'k', 'h', 'l', 'b', 'a', 'h', 'o', 'b', 'a', 'c', 'h', 'd'};
  for (int i = 0; i < 12; ++i) {
    const int id = r.graph.add_camera(i % 6, "vp" + std::to_string(i % 6), fx.building->nav.viewpoints[static_cast<size_t>(i % 6)].position,
                                      test::mix(codes[i], 0.55, 'h'), -1, 2);
    r.graph.connect(id - 1, id);
  }
  r.prediction.nodes.clear();
  r.prediction.edge_probs = {{}};
  for (int i = 0; i < 5; ++i) {
    r.prediction.nodes.push_back({test::mix(codes[i + 3], 0.4, 'h'), -1});
    r.prediction.edge_probs.push_back(std::vector<double>(static_cast<size_t>(i + 1), 0.9));
  }
  r.candidates.clear();
  for (int i = 0; i < 8; ++i) {
    engine::CandidateRecord c;
    c.viewpoint = "vp" + std::to_string(i) + "abcdef";
    c.rel_heading = -0.2 + 0.06 * i;  // 3.4 degrees apart
    c.prob = 0.1 + 0.05 * i;
    c.masked = i % 3 == 0;
    c.mask_rule = "M: visited";
    r.candidates.push_back(c);
  }
  r.teacher = r.candidates[3].viewpoint;
  r.chosen = -1;  // STOP: its "action: STOP" label and the legend share the line under the panorama
  r.stop_masked = false;
  t.steps.push_back(r);
  return t;
}

void expect_no_label_meets_another(const char* what) {
  const auto& labels = ui::placed_labels();
  int texts = 0;
  for (size_t i = 0; i < labels.size(); ++i) {
    texts += !labels[i].reserved;
    for (size_t j = i + 1; j < labels.size(); ++j)
      if (!labels[i].reserved || !labels[j].reserved)  // markers may touch markers; a label may touch neither
        EXPECT_FALSE(labels[i].meets(labels[j])) << what << ": \"" << labels[i].text << "\" meets \"" << labels[j].text << "\"";
  }
  EXPECT_GT(texts, 25) << what << ": too few labels placed to mean anything";
}

}  // namespace

TEST(UiLabels, NoTwoLabelsOfTheDensestStepMeetInOneViewOrSideBySide) {
  Scene& s = scene();
  const engine::Trace t = dense_trace(s.fx);
  ui::EpisodeView v = s.view(3);
  v.trace = &t;
  ui::UiState ui;
  ui.step = 3;
  ui::FrameInput in;
  in.views[0] = &v;
  const cv::Mat one = s.renderer.render(in, ui).clone();
  expect_no_label_meets_another("one view");
  in.views[1] = &v;
  in.view_count = 2;
  s.renderer.render(in, ui);
  expect_no_label_meets_another("side by side");
  cv::imwrite((test::test_output_dir() / "dense.png").string(), one);
}

TEST(UiSceneGraph, RingsEachCameraByItsTrueRoomAndMarksAWrongMerge) {
  Scene& s = scene();
  // step 1 of the fixture, with camera 2 (true region 1, hallway) joined into room 0 (the kitchen's)
  engine::Trace t = s.fx.trace;
  engine::StepRecord& r = t.steps[1];
  ASSERT_GE(r.graph.cameras.size(), 3u);
  const int moved = 2, from = r.graph.cameras[moved].room;
  ASSERT_NE(from, 0);
  auto& cams = r.graph.rooms[static_cast<size_t>(from)].cameras;
  cams.erase(std::remove(cams.begin(), cams.end(), moved), cams.end());
  r.graph.rooms[0].cameras.push_back(moved);
  r.graph.cameras[moved].room = 0;
  // the truth the trace records: camera 1 (vp1) stood in region 0 at step 0, camera 2 (vp2) in region 1 at step 1
  ASSERT_EQ(t.steps[0].viewpoint, "vp1");
  ASSERT_EQ(t.steps[1].viewpoint, "vp2");
  ASSERT_NE(t.steps[0].truth.region, t.steps[1].truth.region);
  const engine::MappingCheck check = engine::check_mapping(t.steps, 1);
  EXPECT_TRUE(check.room_merged[0]);
  EXPECT_TRUE(check.camera_misjoined[moved]);
  EXPECT_FALSE(check.camera_misjoined[1]);
  EXPECT_EQ(check.camera_region[0], -1) << "vp0: no step stood there";
  ui::EpisodeView v = s.view(1);
  v.trace = &t;
  ui::FrameLayout layout;
  ui::UiState ui;
  ui.step = 1;
  ui::FrameInput in;
  in.views[0] = &v;
  layout = ui::frame_layout(in, 1280, 720);
  const cv::Mat img = s.renderer.render(in, ui).clone();
  const ui::SceneGraphLayout l = ui::scene_graph_layout(r, layout.views[0].graph);
  // the merged room: a red ring just outside the disc
  const ImVec2 room0 = l.rooms[0];
  int red = 0;
  for (int a = 0; a < 360; a += 10) {
    const float rad = l.room_radius + 6, x = room0.x + rad * std::cos(a * 0.01745f), y = room0.y + rad * std::sin(a * 0.01745f);
    red += near(at(img, x, y), bgr(ui::kWrong), 40);
  }
  EXPECT_GT(red, 10) << "no red ring round the wrongly merged room";
  cv::imwrite((test::test_output_dir() / "merge.png").string(), img);
}

TEST(ResultPlots, BarHeightsAreProportionalToValuesAndEveryCategoryIsLabelled) {
  const std::vector<std::string> cats = {"kitchen", "bedroom", "hallway"};
  const ui::BarChart c = ui::draw_bar_chart("t", cats, {{"A", {50.0, 100.0, NAN}, {4, 2, 0}}, {"B", {25.0, 0.0, 75.0}, {4, 2, 1}}},
                                            "SR (%)", 100.0);
  ASSERT_EQ(c.bars.size(), 2u);
  const int full = c.baseline_y - c.top_y;
  EXPECT_NEAR(c.bars[0][0].height, full / 2, 1);
  EXPECT_NEAR(c.bars[0][1].height, full, 1);
  EXPECT_EQ(c.bars[0][2].area(), 0) << "no bar where the run has no entry";
  EXPECT_NEAR(c.bars[1][0].height, full / 4, 1);
  EXPECT_NEAR(c.bars[1][2].height, full * 3 / 4, 1);
  ASSERT_EQ(c.category_labels.size(), 3u);
  for (size_t i = 0; i + 1 < c.category_labels.size(); ++i)
    EXPECT_LT(c.category_labels[i].br().x, c.category_labels[i + 1].x) << "category labels overlap";
  // a long title widens the chart rather than running off its edge
  const std::string long_title(90, 'W');
  const ui::BarChart wide = ui::draw_bar_chart(long_title, cats, {{"A", {50.0, 100.0, NAN}, {4, 2, 0}}}, "SR (%)", 100.0);
  int base = 0;
  EXPECT_GE(wide.image.cols, cv::getTextSize(long_title, cv::FONT_HERSHEY_SIMPLEX, 0.62, 1, &base).width + 12);
  // a label's box holds dark text pixels
  const cv::Mat label = c.image(c.category_labels[0]);
  cv::Mat grey;
  cv::cvtColor(label, grey, cv::COLOR_BGR2GRAY);
  EXPECT_GT(cv::countNonZero(grey < 120), 10);
}

TEST(UiTimeline, StripChartDrawsTheCurvesAndMarksTheStepThatPartedFromTheTeacher) {
  Scene& s = scene();
  engine::Trace t = s.fx.trace;
  t.steps[1].teacher = "vpX";  // step 2 of 3 parts from the teacher
  for (auto& r : t.steps) r.stop_prob = 0.9;
  ui::EpisodeView v = s.view(0);
  v.trace = &t;
  ui::UiState ui;
  ui::FrameInput in;
  in.views[0] = &v;
  const ui::FrameLayout layout = ui::frame_layout(in, 1280, 720);
  const cv::Mat img = s.renderer.render(in, ui).clone();
  cv::imwrite((test::test_output_dir() / "timeline.png").string(), img);
  const ui::PanelRect p = layout.views[0].timeline;
  // the upper half of the timeline holds the strip; find the parted mark and the p(STOP) curve
  int red_x_min = 100000, red_x_max = -1, yellow = 0;
  for (int y = static_cast<int>(p.y); y < static_cast<int>(p.y + 36); ++y)
    for (int x = static_cast<int>(p.x + 160); x < static_cast<int>(p.x + p.w - 170); ++x) {
      const cv::Vec3b c = at(img, static_cast<float>(x), static_cast<float>(y));
      if (near(c, bgr(ui::kWrong), 30)) red_x_min = std::min(red_x_min, x), red_x_max = std::max(red_x_max, x);
      yellow += near(c, bgr(ui::kHighlight), 30);
    }
  ASSERT_GE(red_x_max, 0) << "no parted-from-teacher mark";
  EXPECT_LT(red_x_max - red_x_min, 12) << "one mark only: steps 1 and 3 follow the teacher";
  EXPECT_GT(yellow, 30) << "no p(STOP) curve";
  // the mark sits over the middle third of the strip (step 2 of 3)
  const float strip_x0 = p.x + 160, strip_x1 = p.x + p.w - 170;
  const float mid = (red_x_min + red_x_max) / 2.0f;
  EXPECT_GT(mid, strip_x0 + (strip_x1 - strip_x0) * 0.2f);
  EXPECT_LT(mid, strip_x0 + (strip_x1 - strip_x0) * 0.8f);
}

TEST(UiBrowser, TheStopMatrixEnlargesOverTheViewsWithNamesAndCountsAndACellFiltersTheList) {
  Scene& s = scene();
  // a run with many goal and stop types: 20 x 20 cells
  ui::EpisodeList list;
  const std::string codes = "abcdefghijklmnoprstu";
  for (size_t g = 0; g < codes.size(); ++g)
    for (size_t k = 0; k < 3; ++k) {
      engine::Outcome o;
      o.instr_id = "e" + std::to_string(g) + "_" + std::to_string(k);
      o.goal = codes[g];
      o.stop_type = codes[(g + k) % codes.size()];
      o.success = k == 0;
      list.outcomes.push_back(o);
    }
  list.metrics = engine::aggregate(list.outcomes);
  EXPECT_EQ(ui::filter_episodes(list, "", {'c', 'd'}), std::vector<int>({7}));  // goal c, stopped in d: e2_1
  EXPECT_EQ(ui::filter_episodes(list, "", {'c', 'c'}).size(), 1u);
  EXPECT_TRUE(ui::filter_episodes(list, "", {'c', 'z'}).empty());
  ui::EpisodeView v = s.view(1);
  ui::UiState ui;
  ui.step = 1;
  ui.confusion_large = true;
  ui::FrameInput in;
  in.views[0] = &v;
  in.list = &list;
  const ui::FrameLayout l = ui::frame_layout(in, 1280, 720);
  const cv::Mat img = s.renderer.render(in, ui).clone();
  cv::imwrite((test::test_output_dir() / "matrix.png").string(), img);
  // large: cells a person can read a count in, over the episode view's area
  const ui::PanelRect area{l.views[0].header.x, l.views[0].header.y, l.views[0].header.w, l.views[0].timeline.y + l.views[0].timeline.h - l.views[0].header.y};
  const ui::ConfusionLayout c = ui::confusion_layout(list.metrics, ui::content_rect(area), 120.0f);
  ASSERT_EQ(c.goals.size(), 20u);
  EXPECT_GE(c.cells[0][0].w, 25.0f);
  EXPECT_GE(c.cells[0][0].h, 20.0f);
  // the diagonal cell of goal 'a' is shaded green where the plain view has the panorama
  const ui::PanelRect& diag = c.cells[0][0];
  const cv::Vec3b p = at(img, diag.x + 3, diag.y + 3);
  EXPECT_GT(p[1], p[2]) << "green (right type) on the diagonal";
}
