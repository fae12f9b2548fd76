#include "ui/trace_map.h"

#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <string>
#include <unordered_map>

#include "sim/region_codes.h"

namespace toponav::ui {
namespace {

const cv::Scalar kPath(40, 40, 230), kShortest(150, 70, 20), kGoal(60, 170, 40), kBlack(0, 0, 0), kWhite(255, 255, 255);
constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;

void dashed(cv::Mat& img, cv::Point2f a, cv::Point2f b, const cv::Scalar& c, int thickness) {
  const cv::Point2f d = b - a;
  const float len = std::sqrt(d.dot(d));
  if (len < 1e-3f) return;
  constexpr float kDash = 7.0f;
  for (float s = 0; s < len; s += 2 * kDash)
    cv::line(img, a + d * (s / len), a + d * (std::min(len, s + kDash) / len), c, thickness, cv::LINE_AA);
}

void label(cv::Mat& img, const std::string& s, cv::Point at, const cv::Scalar& c) {
  cv::putText(img, s, at, kFont, 0.42, kWhite, 3, cv::LINE_AA);  // halo: readable on any fill
  cv::putText(img, s, at, kFont, 0.42, c, 1, cv::LINE_AA);
}

}  // namespace

cv::Mat draw_trace_map(const sim::Building& b, const engine::Trace& t, const TopDownMapConfig& config) {
  TopDownMap map = draw_top_down_map(b, config);
  const auto& vps = b.nav.viewpoints;
  std::unordered_map<std::string, int> index;
  for (size_t i = 0; i < vps.size(); ++i) index[vps[i].id] = static_cast<int>(i);
  std::vector<int> panel_of(vps.size(), -1);
  for (size_t p = 0; p < map.panels.size(); ++p)
    for (int v : map.panels[p].viewpoints) panel_of[static_cast<size_t>(v)] = static_cast<int>(p);
  auto vp = [&](const std::string& id) {
    auto it = index.find(id);
    if (it == index.end()) throw std::invalid_argument("viewpoint " + id + " is not in building " + b.id);
    return it->second;
  };
  auto at = [&](int v) { return map.panels[static_cast<size_t>(panel_of[static_cast<size_t>(v)])].to_pixel(vps[static_cast<size_t>(v)].position); };
  cv::Mat& img = map.image;
  const char goal = t.episode.goal_region_label;
  // goal rooms: a thick outline of every goal-type region on each floor one of its viewpoints is on
  if (goal) {
    for (size_t p = 0; p < map.panels.size(); ++p) {
      std::vector<int> drawn;
      for (int v : map.panels[p].viewpoints) {
        const sim::Viewpoint& x = vps[static_cast<size_t>(v)];
        if (x.region_code != goal) continue;
        cv::circle(img, at(v), 8, kGoal, 2, cv::LINE_AA);
        if (x.region_index < 0 || std::find(drawn.begin(), drawn.end(), x.region_index) != drawn.end()) continue;
        drawn.push_back(x.region_index);
        for (const sim::Region& r : b.regions)
          if (r.index == x.region_index) {
            const cv::Point2f lo = map.panels[p].to_pixel(r.box.min), hi = map.panels[p].to_pixel(r.box.max);
            cv::rectangle(img, cv::Point(lo), cv::Point(hi), kGoal, 3, cv::LINE_AA);
          }
      }
    }
  }
  // a hop between floors: a ring at each end, labelled with the other end's floor
  auto floor_hop = [&](int a, int c, const cv::Scalar& col) {
    for (const auto& [from, to] : {std::pair{a, c}, std::pair{c, a}}) {
      const cv::Point2f p = at(from);
      cv::circle(img, p, 11, col, 2, cv::LINE_AA);
      label(img, "to floor " + std::to_string(map.panels[static_cast<size_t>(panel_of[static_cast<size_t>(to)])].floor),
            cv::Point(p) + cv::Point(13, -6), col);
    }
  };
  auto segment = [&](int a, int c, const cv::Scalar& col, bool dash, int thickness) {
    if (a == c || panel_of[static_cast<size_t>(a)] < 0 || panel_of[static_cast<size_t>(c)] < 0) return;
    if (panel_of[static_cast<size_t>(a)] != panel_of[static_cast<size_t>(c)]) return floor_hop(a, c, col);
    if (dash) dashed(img, at(a), at(c), col, thickness);
    else cv::line(img, at(a), at(c), col, thickness, cv::LINE_AA);
  };
  for (size_t i = 1; i < t.episode.path.size(); ++i) segment(vp(t.episode.path[i - 1]), vp(t.episode.path[i]), kShortest, true, 2);
  for (size_t i = 1; i < t.trajectory.size(); ++i) segment(vp(t.trajectory[i - 1]), vp(t.trajectory[i]), kPath, false, 3);
  if (!t.trajectory.empty()) {
    const int s = vp(t.trajectory.front()), e = vp(t.trajectory.back());
    if (panel_of[static_cast<size_t>(s)] >= 0) {
      const cv::Point2f p = at(s);
      cv::rectangle(img, cv::Point(p) - cv::Point(6, 6), cv::Point(p) + cv::Point(6, 6), kBlack, cv::FILLED);
      label(img, "start", cv::Point(p) + cv::Point(9, 14), kBlack);
    }
    if (panel_of[static_cast<size_t>(e)] >= 0) {
      const cv::Point2f p = at(e);
      cv::drawMarker(img, p, kPath, cv::MARKER_TILTED_CROSS, 16, 3, cv::LINE_AA);
      label(img, t.stopped ? "stop" : "end (out of steps)", cv::Point(p) + cv::Point(10, -8), kPath);
    }
  }
  // legend line under the map
  cv::Mat out(img.rows + 28, img.cols, img.type(), cv::Scalar(255, 255, 255));
  img.copyTo(out(cv::Rect(0, 0, img.cols, img.rows)));
  int x = 12;
  const int y = img.rows + 19;
  auto key = [&](const std::string& text, const cv::Scalar& c, bool dash) {
    if (dash) dashed(out, cv::Point2f(x, y - 5), cv::Point2f(x + 28, y - 5), c, 2);
    else cv::line(out, cv::Point(x, y - 5), cv::Point(x + 28, y - 5), c, 3, cv::LINE_AA);
    cv::putText(out, text, cv::Point(x + 34, y), kFont, 0.42, kBlack, 1, cv::LINE_AA);
    int base = 0;
    x += 34 + cv::getTextSize(text, kFont, 0.42, 1, &base).width + 18;
  };
  key("agent's path (" + t.instr_id + ", " + t.agent + ")", kPath, false);
  key("shortest path", kShortest, true);
  key(std::string("goal rooms: ") + (goal ? std::string(sim::region_code_name(goal)) : "-"), kGoal, false);
  return out;
}

}  // namespace toponav::ui
