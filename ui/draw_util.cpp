#include "ui/draw_util.h"

#include <algorithm>
#include <cmath>

#include "sim/region_codes.h"

namespace toponav::ui {

Rgb score_color(double p) {
  // Five viridis anchors, interpolated in sRGB (close enough for a score scale).
  static const Rgb k[] = {{68, 1, 84}, {59, 82, 139}, {33, 145, 140}, {94, 201, 98}, {253, 231, 37}};
  const double t = std::clamp(p, 0.0, 1.0) * 4.0;
  const int i = std::min(3, static_cast<int>(t));
  const double f = t - i;
  auto mix = [&](uint8_t a, uint8_t b) { return static_cast<uint8_t>(std::lround(a + (b - a) * f)); };
  return {mix(k[i].r, k[i + 1].r), mix(k[i].g, k[i + 1].g), mix(k[i].b, k[i + 1].b)};
}

namespace {
int g_panel_view = 0;
}

void set_panel_view(int view) { g_panel_view = view; }

// Panels tile the display and the front end clears to kPanelBg (ui::frame_background), so they
// draw no background of their own: one full-screen layer less for llvmpipe to blend per frame.
std::string fit_title(const std::string& title, float width) {
  std::string t = title;
  // whole fields first ("Top-down map   floor 0   subgoal: …   true next room: …"): a number is
  // never cut in half
  while (ImGui::CalcTextSize(t.c_str()).x > width) {
    const size_t cut = t.rfind("   ");
    if (cut == std::string::npos || cut == 0) break;
    t.erase(cut);
  }
  // a single field that is still too long ends in "..." (and at a word boundary where it can)
  if (ImGui::CalcTextSize(t.c_str()).x > width) {
    while (t.size() > 1 && ImGui::CalcTextSize((t + "...").c_str()).x > width) t.pop_back();
    const size_t space = t.rfind(' ');
    if (space != std::string::npos && space > t.size() / 2) t.erase(space);
    t += "...";
  }
  return t;
}

ImDrawList* begin_panel(const char* id, const std::string& title, const PanelRect& r) {
  ImGui::SetNextWindowPos(r.min());
  ImGui::SetNextWindowSize({r.w, r.h});
  ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, {kPanelPad, kPanelPad});
  ImGui::PushStyleVar(ImGuiStyleVar_WindowRounding, 0.0f);
  ImGui::PushStyleColor(ImGuiCol_WindowBg, u32(kPanelBg));
  const std::string name = std::string(id) + "_" + std::to_string(g_panel_view);
  ImGui::Begin(name.c_str(), nullptr,
               ImGuiWindowFlags_NoTitleBar | ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize |
                   ImGuiWindowFlags_NoCollapse | ImGuiWindowFlags_NoSavedSettings |
                   ImGuiWindowFlags_NoScrollbar | ImGuiWindowFlags_NoScrollWithMouse |
                   ImGuiWindowFlags_NoBringToFrontOnFocus | ImGuiWindowFlags_NoBackground);
  ImDrawList* dl = ImGui::GetWindowDrawList();
  // ImGui leaves the border out with the background: draw it as ImGui would
  dl->PushClipRect(r.min(), r.max());  // the window's own clip rect excludes its border
  dl->AddRect(r.min(), r.max(), ImGui::GetColorU32(ImGuiCol_Border), 0.0f, 0, ImGui::GetStyle().WindowBorderSize);
  dl->PopClipRect();
  if (!title.empty()) {
    dl->AddText({r.x + kPanelPad, r.y + 4}, u32(kTitleText), fit_title(title, r.w - 2 * kPanelPad).c_str());
    dl->AddLine({r.x + kPanelPad, r.y + kTitleHeight}, {r.x + r.w - kPanelPad, r.y + kTitleHeight},
                u32(kDimText, 120));
  }
  ImGui::SetCursorScreenPos({r.x + kPanelPad, r.y + kTitleHeight + kPanelPad});
  return dl;
}

namespace {
std::vector<LabelBox> g_labels;
}  // namespace

bool place_label(ImDrawList* dl, const std::vector<ImVec2>& spots, ImU32 col, const std::string& text, ImU32 backdrop) {
  const ImVec2 size = ImGui::CalcTextSize(text.c_str());
  for (const ImVec2& p : spots) {
    const LabelBox box{p.x - 1, p.y, p.x + size.x + 1, p.y + size.y, text};
    if (std::any_of(g_labels.begin(), g_labels.end(), [&](const LabelBox& b) { return b.meets(box); })) continue;
    if ((backdrop >> IM_COL32_A_SHIFT) & 0xFF) dl->AddRectFilled({p.x - 2, p.y - 1}, {p.x + size.x + 2, p.y + size.y + 1}, backdrop);
    dl->AddText(p, col, text.c_str());
    g_labels.push_back(box);
    return true;
  }
  return false;
}

void reserve_label_box(ImVec2 min, ImVec2 max, const std::string& what) { g_labels.push_back({min.x, min.y, max.x, max.y, what, true}); }

void reset_labels() { g_labels.clear(); }

const std::vector<LabelBox>& placed_labels() { return g_labels; }

void end_panel() {
  ImGui::End();
  ImGui::PopStyleColor();
  ImGui::PopStyleVar(2);
}

void dashed_circle(ImDrawList* dl, ImVec2 c, float radius, ImU32 col, float thickness, int dashes) {
  const float step = 2.0f * 3.14159265f / static_cast<float>(2 * dashes);
  for (int i = 0; i < dashes; ++i) {
    const float a0 = 2 * i * step;
    dl->PathArcTo(c, radius, a0, a0 + step, 4);
    dl->PathStroke(col, 0, thickness);
  }
}

void dashed_line(ImDrawList* dl, ImVec2 a, ImVec2 b, ImU32 col, float thickness, float dash) {
  const float dx = b.x - a.x, dy = b.y - a.y;
  const float len = std::sqrt(dx * dx + dy * dy);
  if (len < 1e-3f) return;
  for (float s = 0; s < len; s += 2 * dash) {
    const float e = std::min(len, s + dash);
    dl->AddLine({a.x + dx * s / len, a.y + dy * s / len}, {a.x + dx * e / len, a.y + dy * e / len}, col, thickness);
  }
}

std::vector<std::pair<int, double>> top_k(const engine::ClassDistribution& p, int k) {
  std::vector<std::pair<int, double>> all;
  for (size_t i = 0; i < p.size(); ++i)
    if (p[i] > 0.0) all.emplace_back(static_cast<int>(i), p[i]);
  const size_t n = std::min(all.size(), static_cast<size_t>(std::max(0, k)));
  // ties broken by class index so frames are reproducible
  std::partial_sort(all.begin(), all.begin() + static_cast<std::ptrdiff_t>(n), all.end(),
                    [](const auto& a, const auto& b) { return a.second != b.second ? a.second > b.second : a.first < b.first; });
  all.resize(n);
  return all;
}

std::string code_name(char code) { return code ? std::string(sim::region_code_name(code)) : "?"; }

std::string short_id(const std::string& id) { return id.size() > 8 ? id.substr(0, 8) : id; }

}  // namespace toponav::ui
