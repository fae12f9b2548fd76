#include "ui/episode_browser_panel.h"

#include <algorithm>
#include <cstdio>
#include <set>

#include "ui/draw_util.h"

namespace toponav::ui {

std::vector<int> filter_episodes(const EpisodeList& list, const std::string& tag, std::pair<char, char> cell) {
  std::vector<int> out;
  for (size_t i = 0; i < list.outcomes.size(); ++i) {
    const engine::Outcome& o = list.outcomes[i];
    const auto& tags = o.tags;
    if (!tag.empty() && std::find(tags.begin(), tags.end(), tag) == tags.end()) continue;
    if (cell.first && ((o.goal ? o.goal : '-') != cell.first || (o.stop_type ? o.stop_type : '-') != cell.second)) continue;
    out.push_back(static_cast<int>(i));
  }
  const std::set<std::string> first(list.first.begin(), list.first.end());
  std::stable_partition(out.begin(), out.end(), [&](int i) { return first.count(list.outcomes[i].instr_id) > 0; });
  return out;
}

namespace {

constexpr float kRowLabelW = 86.0f;  //!< px: goal names down the left (the large view: 120)
constexpr float kHeaderH = 16.0f;    //!< px: stop codes across the top

/// Text at `size` px (the font scaled), for labels of rows smaller than the panel font.
void small_text(ImDrawList* dl, ImVec2 p, ImU32 col, const std::string& t, float size) {
  dl->AddText(ImGui::GetFont(), size, p, col, t.c_str());
}
float text_w(const std::string& t, float size) {
  return ImGui::GetFont()->CalcTextSizeA(size, 1e9f, 0.0f, t.c_str()).x;
}

std::string name_of(char code) { return code == '-' ? std::string("no room") : code_name(code); }

/// The matrix: a goal's row labelled with its name, a stop code per column (its name on hover),
/// cells shaded by count (green on the diagonal, red off it) with the count inside when it fits;
/// hover for the full reading, click to list those episodes.
void confusion_matrix(const engine::Metrics& m, ImDrawList* dl, const PanelRect& area, UiState& ui, float label_w = kRowLabelW) {
  const ConfusionLayout l = confusion_layout(m, area, label_w);
  if (l.goals.empty() || l.stops.empty()) {
    text_at(dl, {area.x, area.y}, u32(kDimText), "no stops to tabulate");
    return;
  }
  int peak = 1;
  for (const auto& [g, row] : m.stop_confusion)
    for (const auto& [st, n] : row) peak = std::max(peak, n);
  const ImVec2 mouse = ImGui::GetIO().MousePos;
  const bool hovered = ImGui::IsWindowHovered();
  // labels no taller than a row (a smaller font where rows are thin), so none covers the next
  const float size = std::clamp(l.cells[0][0].h + 1.0f, 8.0f, ImGui::GetFontSize());
  for (size_t j = 0; j < l.stops.size(); ++j) {
    const PanelRect& c = l.cells[0][j];
    const std::string t(1, l.stops[j]);
    small_text(dl, {c.x + (c.w - text_w(t, size)) / 2, area.y + kHeaderH - size - 1}, u32(region_code_color(l.stops[j] == '-' ? 0 : l.stops[j])), t, size);
  }
  for (size_t i = 0; i < l.goals.size(); ++i) {
    const char g = l.goals[i];
    const PanelRect& first = l.cells[i][0];
    std::string label = name_of(g);
    while (label.size() > 3 && text_w(label, size) > label_w - 6) label.pop_back();
    small_text(dl, {area.x, first.y + (first.h - size) / 2}, u32(region_code_color(g)), label, size);
    const auto row = m.stop_confusion.find(g);
    for (size_t j = 0; j < l.stops.size(); ++j) {
      const char st = l.stops[j];
      const PanelRect& c = l.cells[i][j];
      int n = 0;
      if (row != m.stop_confusion.end())
        if (auto it = row->second.find(st); it != row->second.end()) n = it->second;
      const Rgb col = g == st ? Rgb{40, 160, 80} : Rgb{200, 60, 60};
      dl->AddRectFilled(c.min(), c.max(), n ? u32(col, 60 + 195 * n / peak) : IM_COL32(45, 47, 52, 255));
      const bool picked = ui.cell_filter == std::pair<char, char>{g, st};
      if (picked) dl->AddRect({c.x - 1, c.y - 1}, {c.x + c.w + 1, c.y + c.h + 1}, u32(kHighlight), 0, 0, 2.0f);
      if (n) {  // the count inside when it fits the cell; on hover always
        const std::string t = std::to_string(n);
        const float tw = text_w(t, size);
        if (tw <= c.w - 2 && size <= c.h + 2) small_text(dl, {c.x + (c.w - tw) / 2, c.y + (c.h - size) / 2}, u32(kTitleText), t, size);
      }
      if (hovered && c.contains(mouse.x, mouse.y)) {
        ImGui::SetTooltip("goal %s, stopped in %s: %d episode%s%s", name_of(g).c_str(), name_of(st).c_str(), n, n == 1 ? "" : "s",
                          n ? "\nclick to list them (click again to clear)" : "");
        if (n && ImGui::IsMouseClicked(ImGuiMouseButton_Left)) ui.cell_filter = picked ? std::pair<char, char>{0, 0} : std::pair<char, char>{g, st};
      }
    }
  }
}

}  // namespace

ConfusionLayout confusion_layout(const engine::Metrics& m, const PanelRect& area, float label_w) {
  ConfusionLayout l;
  std::set<char> goals, stops;
  for (const auto& [g, row] : m.stop_confusion) {
    goals.insert(g);
    for (const auto& [s, n] : row) stops.insert(s);
  }
  l.goals.assign(goals.begin(), goals.end());
  l.stops.assign(stops.begin(), stops.end());
  if (l.goals.empty() || l.stops.empty()) return l;
  const float cw = std::floor(std::min(30.0f, (area.w - label_w) / static_cast<float>(l.stops.size())));
  const float ch = std::floor(std::min(22.0f, (area.h - kHeaderH) / static_cast<float>(l.goals.size())));
  for (size_t i = 0; i < l.goals.size(); ++i) {
    l.cells.emplace_back();
    for (size_t j = 0; j < l.stops.size(); ++j)
      l.cells.back().push_back({area.x + label_w + j * cw, area.y + kHeaderH + i * ch, cw - 1, ch - 1});
  }
  return l;
}

void draw_episode_browser_panel(const EpisodeList& list, UiState& ui, const PanelRect& panel) {
  ImDrawList* dl = begin_panel("##browser", "Episodes", panel);
  const engine::Metrics& m = list.metrics;
  const bool comparing = !list.compare.empty();
  if (comparing && list.metrics_b) {  // both runs' metrics, A over B
    const engine::Metrics& b = *list.metrics_b;
    for (const auto& [side, r] : {std::pair<const char*, const engine::Metrics*>{"A", &m}, {"B", &b}}) {
      if (r->episodes == 0) ImGui::Text("%s: 0 episodes (an empty shard): nothing scored", side);
      else ImGui::Text("%s: %d  SR %.1f  SPL %.1f  wrong-stop %.1f%%", side, r->episodes, r->sr, r->spl, r->wrong_room_stop_rate);
    }
  } else if (m.episodes == 0) {  // an empty shard: no means to show
    ImGui::TextUnformatted("0 episodes (an empty shard): nothing scored");
  } else {
    ImGui::Text("%d episodes  SR %.1f  OSR %.1f  SPL %.1f", m.episodes, m.sr, m.osr, m.spl);
    ImGui::Text("wrong-room stops: %.1f%% of failures", m.wrong_room_stop_rate);
  }
  if (comparing)
    ImGui::TextColored(ImVec4(0.95f, 0.75f, 0.2f, 1), "A vs B: %zu outcome flips, listed first (ok = A>B)", list.first.size());
  if (comparing && list.paired) {  // is the difference more than chance? (toponav diff's last line)
    const engine::PairedSrDifference& d = *list.paired;
    ImGui::Text("B - A: %+.1f SR on %d shared, 95%% %+.1f .. %+.1f", d.delta, d.entries, d.lo, d.hi);
  }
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
  if (ui.cell_filter.first) {
    const std::string label = "goal " + name_of(ui.cell_filter.first) + ", stop " + name_of(ui.cell_filter.second) + "  [x]";
    ImGui::PushStyleColor(ImGuiCol_Button, ImVec4(0.75f, 0.6f, 0.0f, 1.0f));
    if (ImGui::SmallButton(label.c_str())) ui.cell_filter = {0, 0};
    ImGui::PopStyleColor();
  }
  const std::vector<int> shown = filter_episodes(list, ui.tag_filter, ui.cell_filter);
  const float matrix_h = std::min(340.0f, panel.h * 0.46f);
  const float table_h = panel.y + panel.h - ImGui::GetCursorScreenPos().y - matrix_h - kPanelPad;
  const ImGuiTableFlags flags = ImGuiTableFlags_RowBg | ImGuiTableFlags_ScrollY | ImGuiTableFlags_BordersInnerV |
                                ImGuiTableFlags_SizingFixedFit;
  if (ImGui::BeginTable("##episodes", 5, flags, {panel.w - 2 * kPanelPad, std::max(40.0f, table_h)})) {
    ImGui::TableSetupScrollFreeze(0, 1);
    // fixed widths: fitting to contents takes ImGui a few frames, and a rendered frame has one
    ImGui::TableSetupColumn("episode", ImGuiTableColumnFlags_WidthFixed, 92.0f);
    ImGui::TableSetupColumn("ok", ImGuiTableColumnFlags_WidthFixed, comparing ? 30.0f : 24.0f);
    ImGui::TableSetupColumn("steps", ImGuiTableColumnFlags_WidthFixed, 36.0f);
    ImGui::TableSetupColumn(comparing ? "stop A|B" : "stop", ImGuiTableColumnFlags_WidthFixed, comparing ? 62.0f : 32.0f);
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
      if (other != list.compare.end())
        ImGui::Text("%c>%c|%c>%c", o.goal ? o.goal : '-', o.stop_type ? o.stop_type : '-', other->second.goal ? other->second.goal : '-',
                    other->second.stop_type ? other->second.stop_type : '-');
      else
        ImGui::Text("%c>%c", o.goal ? o.goal : '-', o.stop_type ? o.stop_type : '-');
      ImGui::TableNextColumn();
      std::string tags;
      for (const auto& t : o.tags) tags += (tags.empty() ? "" : " ") + t;
      ImGui::TextUnformatted(tags.c_str());
    }
    ImGui::EndTable();
  }
  const ImVec2 mo{panel.x + kPanelPad, panel.y + panel.h - matrix_h};
  text_at(dl, mo, u32(kHighlight), std::string("where it stopped") + (comparing ? " (A)" : "") + ": goal x stop");
  ImGui::SetCursorScreenPos({panel.x + panel.w - kPanelPad - 62, mo.y - 2});
  if (ImGui::SmallButton(ui.confusion_large ? "close" : "enlarge")) ui.confusion_large = !ui.confusion_large;
  confusion_matrix(m, dl, {mo.x, mo.y + 18, panel.w - 2 * kPanelPad, matrix_h - 22}, ui);
  end_panel();
}

void draw_confusion_panel(const EpisodeList& list, UiState& ui, const PanelRect& area) {
  ImDrawList* dl = begin_panel("##confusion", std::string("Where episodes stopped") + (list.compare.empty() ? "" : " (run A)") +
                                                  ": goal room type (rows) x type of the room stopped in (columns)",
                               area);
  const PanelRect c = content_rect(area);
  ImGui::SetCursorScreenPos({c.x + c.w - 50, area.y + 2});
  if (ImGui::SmallButton("close")) ui.confusion_large = false;
  // a key of the column codes along the bottom
  std::set<char> stops;
  for (const auto& [g, row] : list.metrics.stop_confusion)
    for (const auto& [st, n] : row) stops.insert(st);
  std::string key;
  for (char st : stops) key += (key.empty() ? "" : "  ") + std::string(1, st) + " " + name_of(st);
  const float key_h = 2 * ImGui::GetTextLineHeightWithSpacing();
  ImGui::SetCursorScreenPos({c.x, c.y + c.h - key_h});
  ImGui::PushTextWrapPos(c.x + c.w - 16);
  ImGui::TextColored(ImVec4(0.63f, 0.64f, 0.67f, 1.0f), "%s", key.c_str());
  ImGui::PopTextWrapPos();
  confusion_matrix(list.metrics, dl, {c.x, c.y, c.w, c.h - key_h - 4}, ui, 120.0f);
  end_panel();
}

}  // namespace toponav::ui
