#include "ui/top_down_map.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numeric>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <string>

#include "core/error.h"
#include "sim/region_codes.h"
#include "ui/palette.h"

namespace toponav::ui {
namespace {

// Layout in pixels.
constexpr int kMargin = 12;
constexpr int kTitleH = 30;
constexpr int kCaptionH = 22;
constexpr int kPanelGap = 16;
constexpr int kPanelPad = 10;     // inside a panel, around the world bounds
constexpr int kLegendW = 190;
constexpr int kLegendRow = 18;
constexpr int kBottomH = 40;      // scale bar
constexpr double kWorldMargin = 0.3;  // m around a floor's content
constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
constexpr double kCaptionScale = 0.45;

const cv::Scalar kBlack(0, 0, 0), kWhite(255, 255, 255), kEdge(70, 70, 70), kPanelBg(252, 252, 252),
    kPanelFrame(190, 190, 190);

cv::Scalar bgr(Rgb c) { return cv::Scalar(c.b, c.g, c.r); }
cv::Scalar darker(Rgb c) { return cv::Scalar(c.b * 0.55, c.g * 0.55, c.r * 0.55); }

/// Floor surface under a viewpoint; MatterSim's `height` is the camera height above the floor.
double floor_height(const sim::Viewpoint& v, double default_height) {
  const double h = (v.height > 0.2 && v.height < 3.0) ? v.height : default_height;
  return v.position.z() - h;
}

int nearest(const std::vector<double>& levels, double z) {
  int best = 0;
  for (int i = 1; i < static_cast<int>(levels.size()); ++i)
    if (std::abs(levels[i] - z) < std::abs(levels[best] - z)) best = i;
  return best;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

/// Per level: the regions drawn on it (indices into building.regions), largest first.
std::vector<std::vector<int>> regions_per_level(const sim::Building& b, const FloorLevels& lv) {
  std::vector<std::vector<int>> out(lv.ids.size());
  for (int r = 0; r < static_cast<int>(b.regions.size()); ++r) {
    const sim::Region& reg = b.regions[r];
    for (size_t l = 0; l < lv.ids.size(); ++l) {
      const bool own = b.floors.empty() ? static_cast<int>(l) == nearest(lv.z, reg.box.min.z())
                                        : lv.ids[l] == reg.floor;
      // A flight of stairs is also drawn on the floors it climbs to.
      const bool climbs = reg.code == 's' && lv.z[l] >= reg.box.min.z() + 0.5 && lv.z[l] < reg.box.max.z();
      if (own || climbs) out[l].push_back(r);
    }
  }
  auto area = [&](int r) { const auto s = b.regions[r].box.size(); return s.x() * s.y(); };
  for (auto& v : out) std::stable_sort(v.begin(), v.end(), [&](int a, int c) { return area(a) > area(c); });
  return out;
}

void put_text(cv::Mat& img, const std::string& s, cv::Point at, double scale, const cv::Scalar& c,
              int thickness = 1) {
  cv::putText(img, s, at, kFont, scale, c, thickness, cv::LINE_AA);
}

/// A length in {1, 2, 5} · 10^k metres at most `max_px` long.
double nice_length(double pixels_per_metre, double max_px) {
  double best = 0.1;
  for (double decade = 0.1; decade <= 1000; decade *= 10)
    for (double m : {1.0, 2.0, 5.0})
      if (m * decade * pixels_per_metre <= max_px) best = m * decade;
  return best;
}

void draw_scale_bar(cv::Mat& img, cv::Point origin, double ppm) {
  const double len = nice_length(ppm, 160);
  const int px = static_cast<int>(std::lround(len * ppm));
  cv::line(img, origin, origin + cv::Point(px, 0), kBlack, 2);
  for (int x : {0, px / 2, px}) cv::line(img, origin + cv::Point(x, -5), origin + cv::Point(x, 0), kBlack, 1);
  char text[32];
  std::snprintf(text, sizeof text, len < 1 ? "%.1f m" : "%.0f m", len);
  put_text(img, text, origin + cv::Point(px + 8, 4), 0.45, kBlack);
}

void draw_viewpoint(cv::Mat& img, cv::Point2f p, Rgb c, bool included, int radius, bool on_fill) {
  // On its own region's fill a dot of the same colour would read as hollow, so there it takes a
  // darker shade; an excluded one is white inside.
  if (included) {
    cv::circle(img, p, radius, on_fill ? darker(c) : bgr(c), cv::FILLED, cv::LINE_AA);
    cv::circle(img, p, radius, kWhite, 1, cv::LINE_AA);
    cv::circle(img, p, radius + 1, kBlack, 1, cv::LINE_AA);
  } else {
    cv::circle(img, p, radius, kWhite, cv::FILLED, cv::LINE_AA);
    cv::circle(img, p, radius, bgr(c), 2, cv::LINE_AA);
    cv::circle(img, p, radius + 1, kBlack, 1, cv::LINE_AA);
  }
}

Rgb viewpoint_color(const sim::Building& b, const sim::Viewpoint& v) {
  const char code = v.region_code ? v.region_code : b.region_code(v.region_index);
  return region_code_color(code);
}

std::string caption(const MapPanel& p) {
  char text[96];
  const double z = std::abs(p.z) < 0.005 ? 0.0 : p.z;  // no "-0.00"
  std::snprintf(text, sizeof text, "floor %d   z %.2f m   %zu viewpoints", p.floor, z, p.viewpoints.size());
  return text;
}

void draw_panel(cv::Mat& img, const sim::Building& b, const MapPanel& panel,
                const std::vector<int>& regions, const TopDownMapConfig& cfg) {
  cv::rectangle(img, panel.rect, kPanelBg, cv::FILLED);
  cv::rectangle(img, panel.rect, kPanelFrame, 1);
  put_text(img, caption(panel), panel.rect.tl() + cv::Point(0, -7), kCaptionScale, kBlack);

  auto box_rect = [&](const sim::Box& box) {
    const cv::Point2f a = panel.to_pixel(box.min), c = panel.to_pixel(box.max);
    return cv::Rect(cv::Point(static_cast<int>(std::lround(a.x)), static_cast<int>(std::lround(c.y))),
                    cv::Point(static_cast<int>(std::lround(c.x)), static_cast<int>(std::lround(a.y))));
  };
  for (int r : regions) {
    const Rgb c = region_code_color(b.regions[r].code);
    cv::rectangle(img, box_rect(b.regions[r].box), bgr(c), cv::FILLED);
  }
  for (int r : regions) cv::rectangle(img, box_rect(b.regions[r].box), darker(region_code_color(b.regions[r].code)), 1);

  const int radius = std::clamp(static_cast<int>(std::lround(0.15 * panel.pixels_per_metre)), 3, 6);
  const auto& vps = b.nav.viewpoints;
  const auto& adj = b.nav.unobstructed;
  for (size_t a = 0; a < panel.viewpoints.size(); ++a)
    for (size_t k = a + 1; k < panel.viewpoints.size(); ++k) {
      const int i = panel.viewpoints[a], j = panel.viewpoints[k];
      if (static_cast<size_t>(i) >= adj.size() || static_cast<size_t>(j) >= adj[i].size()) continue;
      if (!adj[i][j] || !vps[i].included || !vps[j].included) continue;
      cv::line(img, panel.to_pixel(vps[i].position), panel.to_pixel(vps[j].position), kEdge, 1, cv::LINE_AA);
    }
  for (int i : panel.viewpoints)
    draw_viewpoint(img, panel.to_pixel(vps[i].position), viewpoint_color(b, vps[i]), vps[i].included, radius,
                   !regions.empty());

  if (!cfg.labels) return;
  // Labels go last, in the region's top-left corner: viewpoints sit in room interiors.
  for (int r : regions) {
    const sim::Region& reg = b.regions[r];
    const cv::Rect rect = box_rect(reg.box);
    const std::string full = std::string(1, reg.code) + " " + std::string(sim::region_code_name(reg.code));
    const std::string code(1, reg.code);
    int base = 0;
    const cv::Size full_size = cv::getTextSize(full, kFont, 0.4, 1, &base);
    const cv::Size code_size = cv::getTextSize(code, kFont, 0.4, 1, &base);
    const std::string& text = full_size.width + 6 <= rect.width ? full : code;
    if (code_size.width + 4 > rect.width || code_size.height + 4 > rect.height) continue;
    put_text(img, text, rect.tl() + cv::Point(3, code_size.height + 3), 0.4,
             bgr(text_color_on(region_code_color(reg.code))));
  }
}

int draw_legend(cv::Mat& img, cv::Point at, const std::vector<char>& codes) {
  put_text(img, "legend", at + cv::Point(0, 12), 0.45, kBlack);
  int y = at.y + 22;
  for (char code : codes) {
    const Rgb c = region_code_color(code);
    cv::rectangle(img, cv::Rect(at.x, y, 14, 14), bgr(c), cv::FILLED);
    cv::rectangle(img, cv::Rect(at.x, y, 14, 14), darker(c), 1);
    put_text(img, std::string(1, code) + "  " + std::string(sim::region_code_name(code)),
             at + cv::Point(22, y - at.y + 11), 0.4, kBlack);
    y += kLegendRow;
  }
  y += 6;
  draw_viewpoint(img, cv::Point2f(at.x + 7, y + 7), Rgb{150, 150, 150}, true, 5, false);
  put_text(img, "viewpoint", cv::Point(at.x + 22, y + 11), 0.4, kBlack);
  y += kLegendRow;
  draw_viewpoint(img, cv::Point2f(at.x + 7, y + 7), Rgb{150, 150, 150}, false, 5, false);
  put_text(img, "excluded viewpoint", cv::Point(at.x + 22, y + 11), 0.4, kBlack);
  y += kLegendRow;
  cv::line(img, cv::Point(at.x, y + 7), cv::Point(at.x + 14, y + 7), kEdge, 1, cv::LINE_AA);
  put_text(img, "unobstructed edge", cv::Point(at.x + 22, y + 11), 0.4, kBlack);
  return y + kLegendRow - at.y;
}

/// Codes shown in the legend: those of drawn regions and viewpoints, in MP3D table order.
std::vector<char> legend_codes(const sim::Building& b, const std::vector<MapPanel>& panels,
                               const std::vector<std::vector<int>>& regions) {
  std::vector<char> present;
  for (const auto& rs : regions)
    for (int r : rs) present.push_back(b.regions[r].code);
  for (const auto& p : panels)
    for (int i : p.viewpoints) {
      const auto& v = b.nav.viewpoints[i];
      present.push_back(v.region_code ? v.region_code : b.region_code(v.region_index));
    }
  std::vector<char> out;
  for (const auto& rc : sim::kRegionCodes)
    if (std::find(present.begin(), present.end(), rc.code) != present.end()) out.push_back(rc.code);
  return out;
}

}  // namespace

cv::Point2f MapPanel::to_pixel(const Eigen::Vector3d& p) const {
  return {static_cast<float>(rect.x + kPanelPad + (p.x() - world_min.x()) * pixels_per_metre),
          static_cast<float>(rect.y + kPanelPad + (world_max.y() - p.y()) * pixels_per_metre)};
}

FloorLevels floor_levels(const sim::Building& b) {
  FloorLevels lv;
  const auto& vps = b.nav.viewpoints;
  std::vector<double> fz;
  for (const auto& v : vps) fz.push_back(floor_height(v, b.camera_height));

  if (!b.floors.empty()) {
    std::vector<sim::Floor> floors = b.floors;
    std::stable_sort(floors.begin(), floors.end(), [](auto& a, auto& c) { return a.z_floor < c.z_floor; });
    for (const auto& f : floors) lv.ids.push_back(f.index), lv.z.push_back(f.z_floor);
  } else if (!vps.empty()) {
    // Stairs viewpoints would chain the floors together, so they join only after clustering.
    std::vector<double> zs;
    for (size_t i = 0; i < vps.size(); ++i)
      if (vps[i].region_code != 's') zs.push_back(fz[i]);
    if (zs.empty()) zs = fz;
    std::sort(zs.begin(), zs.end());
    std::vector<double> cluster{zs[0]};
    for (size_t i = 1; i <= zs.size(); ++i) {
      if (i == zs.size() || zs[i] - zs[i - 1] > FloorLevels::kFloorGap) {
        lv.ids.push_back(static_cast<int>(lv.ids.size()));
        lv.z.push_back(median(cluster));
        cluster.clear();
      }
      if (i < zs.size()) cluster.push_back(zs[i]);
    }
  } else {
    lv.ids.push_back(0);
    lv.z.push_back(0.0);
  }
  for (double z : fz) lv.viewpoint_level.push_back(nearest(lv.z, z));
  return lv;
}

TopDownMap draw_top_down_map(const sim::Building& b, const TopDownMapConfig& cfg) {
  const FloorLevels lv = floor_levels(b);
  const auto all_regions = regions_per_level(b, lv);

  std::vector<int> levels(lv.ids.size());
  std::iota(levels.begin(), levels.end(), 0);
  if (cfg.floor >= 0) {
    const auto it = std::find(lv.ids.begin(), lv.ids.end(), cfg.floor);
    if (it == lv.ids.end()) {
      std::string have;
      for (int id : lv.ids) have += (have.empty() ? "" : ", ") + std::to_string(id);
      throw toponav::Error("--floor", "building " + b.id + " has no floor " + std::to_string(cfg.floor) +
                                          " (floors: " + have + ")");
    }
    levels = {static_cast<int>(it - lv.ids.begin())};
  }
  if (!cfg.floors.empty()) {
    levels.clear();
    for (size_t l = 0; l < lv.ids.size(); ++l)
      if (std::find(cfg.floors.begin(), cfg.floors.end(), lv.ids[l]) != cfg.floors.end()) levels.push_back(static_cast<int>(l));
    if (levels.size() != cfg.floors.size())
      throw toponav::Error("map", "building " + b.id + " lacks a floor of the ones asked for");
  }

  // World bounds per panel.
  TopDownMap map;
  std::vector<std::vector<int>> regions;
  double longest = 1.0;
  for (int l : levels) {
    MapPanel p;
    p.floor = lv.ids[l];
    p.z = lv.z[l];
    for (int i = 0; i < b.nav.size(); ++i)
      if (lv.viewpoint_level[i] == l) p.viewpoints.push_back(i);
    Eigen::Vector2d lo = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
    for (int r : all_regions[l]) {
      lo = lo.cwiseMin(b.regions[r].box.min.head<2>());
      hi = hi.cwiseMax(b.regions[r].box.max.head<2>());
    }
    for (int i : p.viewpoints) {
      lo = lo.cwiseMin(b.nav.viewpoints[i].position.head<2>());
      hi = hi.cwiseMax(b.nav.viewpoints[i].position.head<2>());
    }
    if (!(lo.x() <= hi.x())) lo = hi = Eigen::Vector2d::Zero();
    p.world_min = lo - Eigen::Vector2d::Constant(kWorldMargin);
    p.world_max = hi + Eigen::Vector2d::Constant(kWorldMargin);
    longest = std::max(longest, (p.world_max - p.world_min).maxCoeff());
    map.panels.push_back(std::move(p));
    regions.push_back(all_regions[l]);
  }
  const double ppm = cfg.pixels_per_metre > 0 ? cfg.pixels_per_metre
                                              : std::clamp(cfg.max_panel_px / longest, 4.0, 100.0);

  // Layout: title, panels side by side under their captions, legend on the right, scale bar below.
  int x = kMargin, panels_h = 0;
  for (auto& p : map.panels) {
    p.pixels_per_metre = ppm;
    const Eigen::Vector2d ext = (p.world_max - p.world_min) * ppm;
    p.rect = cv::Rect(x, kTitleH + kCaptionH, static_cast<int>(std::ceil(ext.x())) + 2 * kPanelPad,
                      static_cast<int>(std::ceil(ext.y())) + 2 * kPanelPad);
    int base = 0;
    const int caption_w = cv::getTextSize(caption(p), kFont, kCaptionScale, 1, &base).width;
    x += std::max(p.rect.width, caption_w + 8) + kPanelGap;
    panels_h = std::max(panels_h, p.rect.height);
  }
  const std::vector<char> codes = legend_codes(b, map.panels, regions);
  const int legend_h = cfg.legend ? 22 + kLegendRow * static_cast<int>(codes.size() + 3) + 6 : 0;
  const int width = x - kPanelGap + (cfg.legend ? kPanelGap + kLegendW : 0) + kMargin;
  const int height = kTitleH + std::max(kCaptionH + panels_h, legend_h) + kBottomH;
  map.image = cv::Mat(height, width, CV_8UC3, kWhite);

  put_text(map.image, b.id.empty() ? "top-down map" : b.id + "  -  top-down map",
           cv::Point(kMargin, 21), 0.6, kBlack, 1);
  for (size_t k = 0; k < map.panels.size(); ++k) draw_panel(map.image, b, map.panels[k], regions[k], cfg);
  if (cfg.legend) draw_legend(map.image, cv::Point(width - kMargin - kLegendW, kTitleH), codes);
  draw_scale_bar(map.image, cv::Point(kMargin + 2, height - kBottomH / 2), ppm);
  return map;
}

}  // namespace toponav::ui
