#include "ui/palette.h"

#include <array>
#include <cmath>

#include "sim/region_codes.h"

namespace toponav::ui {
namespace {

constexpr Rgb hex(uint32_t v) {
  return {static_cast<uint8_t>(v >> 16), static_cast<uint8_t>(v >> 8), static_cast<uint8_t>(v)};
}

// In sim::kRegionCodes order. Hand-picked anchors (bathroom blue, bedroom purple, kitchen red,
// dining orange, living green, hallway pale, stairs dark grey), the rest chosen to maximise the
// smallest CIELAB distance to all others with saturation ≤ 0.6 so fills stay calm.
constexpr std::array<Rgb, sim::kNumRegionCodes> kRegionColors{{
    hex(0x4E9BE6),  // a bathroom
    hex(0x9B7FD1),  // b bedroom
    hex(0xCCCC8F),  // c closet
    hex(0xF28E2B),  // d dining room
    hex(0xEDD86B),  // e entryway
    hex(0x79F29D),  // f family room
    hex(0xA8A29E),  // g garage
    hex(0xE6E3D3),  // h hallway
    hex(0xB5651D),  // i library
    hex(0x61F2F2),  // j laundry room
    hex(0xE15759),  // k kitchen
    hex(0x4FA04B),  // l living room
    hex(0xB35D9C),  // m meeting room
    hex(0xBCE65C),  // n lounge
    hex(0x2E8C86),  // o office
    hex(0x99734C),  // p porch
    hex(0xFFBE7D),  // r rec room
    hex(0x6F6A68),  // s stairs
    hex(0xC2C7F2),  // t toilet
    hex(0x61F261),  // u utility room
    hex(0xF2A7CF),  // v tv room
    hex(0x7E61F2),  // w workout room
    hex(0x7E8A3A),  // x outdoor
    hex(0x9ADBB0),  // y balcony
    hex(0xF261F2),  // z other room
    hex(0x8C3B3B),  // B bar
    hex(0xF2619B),  // C classroom
    hex(0xF29B91),  // D dining booth
    hex(0x3FB8E0),  // S spa
    hex(0xF291F2),  // Z junk
}};

uint64_t splitmix64(uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

Rgb hsv(double h, double s, double v) {
  const double c = v * s, hp = h * 6.0, x = c * (1.0 - std::abs(std::fmod(hp, 2.0) - 1.0));
  double r = 0, g = 0, b = 0;
  switch (static_cast<int>(hp) % 6) {
    case 0: r = c; g = x; break;
    case 1: r = x; g = c; break;
    case 2: g = c; b = x; break;
    case 3: g = x; b = c; break;
    case 4: r = x; b = c; break;
    default: r = c; b = x; break;
  }
  const double m = v - c;
  auto byte = [&](double t) { return static_cast<uint8_t>(std::lround((t + m) * 255.0)); };
  return {byte(r), byte(g), byte(b)};
}

}  // namespace

Rgb region_code_color(char code) {
  const auto i = sim::region_code_index(code);
  return i ? kRegionColors[*i] : kUnknownColor;
}

Rgb id_color(int id) {
  if (id < 0) return {0, 0, 0};
  // Golden-ratio hue steps keep consecutive ids (objects of one room) far apart on the wheel;
  // the hash only varies saturation and value.
  const uint64_t h = splitmix64(static_cast<uint64_t>(id));
  const double hue = std::fmod(0.13 + 0.6180339887498949 * id, 1.0);
  const double sat = 0.45 + 0.40 * static_cast<double>((h >> 16) & 0xFF) / 255.0;
  const double val = 0.65 + 0.35 * static_cast<double>((h >> 24) & 0xFF) / 255.0;
  return hsv(hue, sat, val);
}

Rgb text_color_on(Rgb bg) {
  // Rec. 709 luma on gamma-encoded values: a cheap, adequate contrast test for labels.
  const double luma = 0.2126 * bg.r + 0.7152 * bg.g + 0.0722 * bg.b;
  return luma > 110 ? Rgb{0, 0, 0} : Rgb{255, 255, 255};
}

}  // namespace toponav::ui
