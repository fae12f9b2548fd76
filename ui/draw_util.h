#pragma once
/// @file
/// @brief Small drawing helpers shared by the panels: panel windows at fixed rectangles, colours,
/// dashed shapes, top-k of a distribution.
#include <imgui.h>

#include <string>
#include <utility>
#include <vector>

#include "engine/perception.h"
#include "ui/frame_layout.h"
#include "ui/palette.h"

namespace toponav::ui {

/// @brief Panel background and text colours (a dark theme: rendered frames read on any screen).
inline constexpr Rgb kPanelBg{30, 32, 36};
inline constexpr Rgb kTitleText{235, 235, 235};
inline constexpr Rgb kDimText{160, 164, 170};
inline constexpr Rgb kHighlight{255, 214, 0};   //!< the current node / the chosen action
inline constexpr Rgb kTeacher{80, 220, 120};    //!< the teacher's action
inline constexpr Rgb kMasked{95, 95, 100};      //!< masked actions
inline constexpr Rgb kPathSoFar{230, 40, 40};
inline constexpr Rgb kRight{70, 200, 90};      //!< hindsight: the imagination was right
inline constexpr Rgb kWrong{235, 70, 60};      //!< hindsight: it was wrong; a wrong merge
inline constexpr Rgb kSplit{255, 150, 40};     //!< a true room split over several room nodes
inline constexpr Rgb kShortestPath{255, 255, 255};

/// @brief `c` as an ImGui colour with alpha `a` in [0, 255].
inline ImU32 u32(Rgb c, int a = 255) { return IM_COL32(c.r, c.g, c.b, a); }

/// @brief Colour of an action score in [0, 1]: dark blue (0) through teal to yellow (1), as
/// viridis, so order reads without a legend and grey stays free for masked actions.
Rgb score_color(double p);

/// @brief Opens an ImGui window covering `r` exactly (no title bar, no moving, no scrolling) and
/// draws `title` in its first line. Returns the window's draw list. Always call end_panel().
ImDrawList* begin_panel(const char* id, const std::string& title, const PanelRect& r);
/// @brief Which episode view the next panels belong to (0 or 1): appended to window ids, since
/// ImGui names windows globally and side by side draws every panel twice.
void set_panel_view(int view);
void end_panel();

/// @brief Dashed circle outline (imagined nodes).
void dashed_circle(ImDrawList* dl, ImVec2 c, float radius, ImU32 col, float thickness = 1.5f, int dashes = 12);
/// @brief Dashed segment.
void dashed_line(ImDrawList* dl, ImVec2 a, ImVec2 b, ImU32 col, float thickness = 1.5f, float dash = 6.0f);

/// @brief The k most probable classes (index into sim::kRegionCodes, probability), best first;
/// zero-probability classes are left out.
std::vector<std::pair<int, double>> top_k(const engine::ClassDistribution& p, int k);

/// @brief "kitchen" for 'k'; "?" for 0.
std::string code_name(char code);
/// @brief Short "a1b2c3d4" form of a viewpoint id.
std::string short_id(const std::string& id);

/// @brief `title` shortened to `width` px: its trailing fields (separated by three spaces) left
/// out first, so a figure is shown whole or not at all; then "..." (the panel titles use this).
std::string fit_title(const std::string& title, float width);

/// @brief A label's box on screen, px.
struct LabelBox {
  float x0, y0, x1, y1;
  std::string text;
  bool reserved = false;  //!< a marker or node kept free of labels, not a label itself
  bool meets(const LabelBox& o) const { return x0 < o.x1 && o.x0 < x1 && y0 < o.y1 && o.y0 < y1; }
};

/// @brief Places a label where it covers no label placed earlier in the frame: the first of
/// `spots` (top-left corners, best first) whose box is free, drawn there (on `backdrop` when its
/// alpha is non-zero). When every spot is taken the label is left out — hover tooltips still
/// carry what it says — and false is returned. `text` may hold line breaks.
bool place_label(ImDrawList* dl, const std::vector<ImVec2>& spots, ImU32 col, const std::string& text, ImU32 backdrop = 0);
/// @brief Reserves a box no later label may cover (a marker, a legend) without drawing anything.
void reserve_label_box(ImVec2 min, ImVec2 max, const std::string& what);
/// @brief Forgets every placed label: called at the start of each frame by draw_frame.
void reset_labels();
/// @brief The labels placed since the last reset (tests check that none meet).
const std::vector<LabelBox>& placed_labels();

/// @brief Text with its top-left at `p`, clipped to the window.
inline void text_at(ImDrawList* dl, ImVec2 p, ImU32 col, const std::string& s) { dl->AddText(p, col, s.c_str()); }

}  // namespace toponav::ui
