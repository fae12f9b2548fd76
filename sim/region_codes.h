#pragma once
/// @file
/// @brief Matterport3D's 30 one-letter region codes in one table.
#include <array>
#include <optional>
#include <string>
#include <string_view>

namespace toponav::sim {

struct RegionCode {
  char code;               //!< MP3D one-letter code, e.g. 'k'
  std::string_view name;   //!< short English name, e.g. "kitchen"
};

/// All 30 codes in MP3D's label2index order (index 0 = 'a' ... 29 = 'Z').
inline constexpr std::array<RegionCode, 30> kRegionCodes{{
    {'a', "bathroom"}, {'b', "bedroom"}, {'c', "closet"}, {'d', "dining room"},
    {'e', "entryway"}, {'f', "family room"}, {'g', "garage"}, {'h', "hallway"},
    {'i', "library"}, {'j', "laundry room"}, {'k', "kitchen"}, {'l', "living room"},
    {'m', "meeting room"}, {'n', "lounge"}, {'o', "office"}, {'p', "porch"},
    {'r', "rec room"}, {'s', "stairs"}, {'t', "toilet"}, {'u', "utility room"},
    {'v', "tv room"}, {'w', "workout room"}, {'x', "outdoor"}, {'y', "balcony"},
    {'z', "other room"}, {'B', "bar"}, {'C', "classroom"}, {'D', "dining booth"},
    {'S', "spa"}, {'Z', "junk"},
}};

inline constexpr int kNumRegionCodes = 30;

/// @brief MP3D's "other room": the code, and its index in kRegionCodes, that a region of no known
/// type falls back to.
inline constexpr char kOtherRoomCode = 'z';
inline constexpr int kOtherRoomIndex = 24;
static_assert(kRegionCodes[kOtherRoomIndex].code == kOtherRoomCode);

/// @brief Index of a code in kRegionCodes, or nullopt for an unknown code.
std::optional<int> region_code_index(char code);
/// @brief Index for a code given as a string of length one; nullopt otherwise.
std::optional<int> region_code_index(std::string_view code);
/// @brief Name of a code ("kitchen"); "unknown" when not a code.
std::string_view region_code_name(char code);

}  // namespace toponav::sim
