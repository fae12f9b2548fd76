#include "ui/episode_browser_panel.h"

#include <algorithm>
#include <cstdio>
#include <set>

#include "ui/draw_util.h"

namespace toponav::ui {

std::vector<int> filter_episodes(const EpisodeList& list, const std::string& tag) {
  std::vector<int> out;
  for (size_t i = 0; i < list.outcomes.size(); ++i) {
    const auto& tags = list.outcomes[i].tags;
    if (tag.empty() || std::find(tags.begin(), tags.end(), tag) != tags.end()) out.push_back(static_cast<int>(i));
  }
  const std::set<std::string> first(list.first.begin(), list.first.end());
  std::stable_partition(out.begin(), out.end(), [&](int i) { return first.count(list.outcomes[i].instr_id) > 0; });
  return out;
}

namespace {

void confusion_matrix(const engine::Metrics& m, ImDrawList* dl, ImVec2 o, float max_w, float max_h) {
  std::set<char> goals, stops;
  int peak = 1;
  for (const auto& [g, row] : m.stop_confusion) {
    goals.insert(g);
    for (const auto& [s, n] : row) {
      stops.insert(s);
      peak = std::max(peak, n);
    }
  }
  if (goals.empty()) {
    text_at(dl, o, u32(kDimText), "no stops to tabulate");
    return;
  }
  const float cell = std::floor(std::min({18.0f, (max_w - 16) / (stops.size() + 1), (max_h - 16) / (goals.size() + 1)}));
  text_at(dl, {o.x, o.y}, u32(kDimText), "goal \\ stop");
  const float x0 = o.x + 16, y0 = o.y + 16;
  int j = 0;
  for (char s : stops) text_at(dl, {x0 + (++j) * cell + 4, y0}, u32(region_code_color(s == '-' ? 0 : s)), std::string(1, s));
  int i = 0;
  for (char g : goals) {
    ++i;
    const float y = y0 + i * cell;
    text_at(dl, {x0 + 4, y + 2}, u32(region_code_color(g)), std::string(1, g));
    j = 0;
    for (char s : stops) {
      ++j;
      const auto row = m.stop_confusion.find(g);
      const auto it = row->second.find(s);
      const int n = it == row->second.end() ? 0 : it->second;
      const ImVec2 a{x0 + j * cell, y}, b{x0 + (j + 1) * cell - 1, y + cell - 1};
      const Rgb col = g == s ? Rgb{40, 160, 80} : Rgb{200, 60, 60};
      dl->AddRectFilled(a, b, n ? u32(col, 60 + 195 * n / peak) : IM_COL32(45, 47, 52, 255));
      if (n) text_at(dl, {a.x + 3, a.y + 2}, u32(kTitleText), std::to_string(n));
    }
  }
}

}  // namespace

void draw_episode_browser_panel(const EpisodeList& list, UiState& ui, const PanelRect& panel) {
  ImDrawList* dl = begin_panel("##browser", "Episodes", panel);
  const engine::Metrics& m = list.metrics;
  ImGui::Text("%d episodes  SR %.1f  OSR %.1f  SPL %.1f", m.episodes, m.sr, m.osr, m.spl);
  ImGui::Text("wrong-room %.1f%% of failures, stop %.1f%%", m.wrong_room_rate, m.wrong_room_stop_rate);
  const bool comparing = !list.compare.empty();
  if (comparing)
    ImGui::TextColored(ImVec4(0.95f, 0.75f, 0.2f, 1), "A vs B: %zu outcome flips, listed first (ok = A>B)", list.first.size());
  // filters
  auto filter_button = [&](const std::string& tag, const std::string& label) {
    const bool on = ui.tag_filter == tag;
    if (on) ImGui::PushStyleColor(ImGuiCol_Button, ImVec4(0.75f, 0.6f, 0.0f, 1.0f));
    if (ImGui::SmallButton(label.c_str())) ui.tag_filter = tag;
    if (on) ImGui::PopStyleColor();
  };
  filter_button("", "all");
  float x = ImGui::GetItemRectMax().x;
  for (const auto& tag : engine::kFailureTags) {
    const auto it = m.tags.find(tag);
    const int n = it == m.tags.end() ? 0 : it->second;
    if (n == 0) continue;
    const std::string label = tag + " " + std::to_string(n);
    const float w = ImGui::CalcTextSize(label.c_str()).x + 12;
    if (x + w < panel.x + panel.w - kPanelPad) ImGui::SameLine();
    filter_button(tag, label);
    x = ImGui::GetItemRectMax().x;
  }
  const std::vector<int> shown = filter_episodes(list, ui.tag_filter);
  const float matrix_h = std::min(200.0f, panel.h * 0.36f);
  const float table_h = panel.y + panel.h - ImGui::GetCursorScreenPos().y - matrix_h - kPanelPad;
  const ImGuiTableFlags flags = ImGuiTableFlags_RowBg | ImGuiTableFlags_ScrollY | ImGuiTableFlags_BordersInnerV |
                                ImGuiTableFlags_SizingFixedFit;
  if (ImGui::BeginTable("##episodes", 5, flags, {panel.w - 2 * kPanelPad, std::max(40.0f, table_h)})) {
    ImGui::TableSetupScrollFreeze(0, 1);
    // fixed widths: fitting to contents takes ImGui a few frames, and a rendered frame has one
    ImGui::TableSetupColumn("episode", ImGuiTableColumnFlags_WidthFixed, 92.0f);
    ImGui::TableSetupColumn("ok", ImGuiTableColumnFlags_WidthFixed, comparing ? 30.0f : 24.0f);
    ImGui::TableSetupColumn("steps", ImGuiTableColumnFlags_WidthFixed, 36.0f);
    ImGui::TableSetupColumn("stop", ImGuiTableColumnFlags_WidthFixed, 32.0f);
    ImGui::TableSetupColumn("tags", ImGuiTableColumnFlags_WidthStretch);
    ImGui::TableHeadersRow();
    for (int i : shown) {
      const engine::Outcome& o = list.outcomes[static_cast<size_t>(i)];
      ImGui::TableNextRow();
      ImGui::TableNextColumn();
      if (ImGui::Selectable(o.instr_id.c_str(), ui.selected_episode == i, ImGuiSelectableFlags_SpanAllColumns)) {
        ui.selected_episode = i;
        ui.picked_episode = i;
      }
      ImGui::TableNextColumn();
      const ImVec4 good(0.3f, 0.85f, 0.45f, 1), bad(0.9f, 0.3f, 0.3f, 1);
      const auto other = list.compare.find(o.instr_id);
      if (other != list.compare.end()) {  // A's outcome > B's, e.g. "y>n"
        ImGui::TextColored(o.success ? good : bad, o.success ? "y" : "n");
        ImGui::SameLine(0, 0);
        ImGui::TextUnformatted(">");
        ImGui::SameLine(0, 0);
        ImGui::TextColored(other->second.success ? good : bad, other->second.success ? "y" : "n");
      } else {
        ImGui::TextColored(o.success ? good : bad, o.success ? "yes" : "no");
      }
      ImGui::TableNextColumn();
      ImGui::Text("%d", o.steps);
      ImGui::TableNextColumn();
      ImGui::Text("%c>%c", o.goal ? o.goal : '-', o.stop_type ? o.stop_type : '-');
      ImGui::TableNextColumn();
      std::string tags;
      for (const auto& t : o.tags) tags += (tags.empty() ? "" : " ") + t;
      ImGui::TextUnformatted(tags.c_str());
    }
    ImGui::EndTable();
  }
  const ImVec2 mo{panel.x + kPanelPad, panel.y + panel.h - matrix_h};
  text_at(dl, mo, u32(kHighlight), "stop-location confusion (goal type x stop type)");
  confusion_matrix(m, dl, {mo.x, mo.y + 16}, panel.w - 2 * kPanelPad, matrix_h - 20);
  end_panel();
}

}  // namespace toponav::ui
