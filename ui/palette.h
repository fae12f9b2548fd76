#pragma once
/// @file
/// @brief Presentation colours: one per MP3D region code, and a stable hash colour per id.
#include <cstdint>

namespace toponav::ui {

/// @brief An 8-bit sRGB colour (OpenCV callers swap to BGR themselves).
struct Rgb {
  uint8_t r = 0, g = 0, b = 0;
  bool operator==(const Rgb&) const = default;
};

/// @brief Colour of a region type, distinct for all 30 MP3D codes (pairwise CIE76 ΔE > 20; put
/// labels in text_color_on()). Unknown codes (including 0, "unlabelled") get kUnknownColor.
Rgb region_code_color(char code);

/// @brief Colour for codes that are not MP3D region codes.
inline constexpr Rgb kUnknownColor{245, 245, 245};

/// @brief Stable pseudo-random colour for an id (region index, object id) in id images:
/// consecutive ids get far-apart hues; -1 (none / miss) is black.
Rgb id_color(int id);

/// @brief Black or white, whichever reads better as text on `background`.
Rgb text_color_on(Rgb background);

}  // namespace toponav::ui
