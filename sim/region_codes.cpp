#include "sim/region_codes.h"

namespace toponav::sim {

std::optional<int> region_code_index(char code) {
  for (int i = 0; i < kNumRegionCodes; ++i)
    if (kRegionCodes[i].code == code) return i;
  return std::nullopt;
}

std::optional<int> region_code_index(std::string_view code) {
  if (code.size() != 1) return std::nullopt;
  return region_code_index(code[0]);
}

std::string_view region_code_name(char code) {
  auto i = region_code_index(code);
  return i ? kRegionCodes[*i].name : std::string_view("unknown");
}

}  // namespace toponav::sim
