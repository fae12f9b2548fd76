// toponav parse "INSTRUCTION": the goal the instruction parser reads (engine/instruction.h), as
// one JSON object on stdout: the room code and its name (null when no room is named) and the
// object class (null when none).
#include <cstdio>
#include <nlohmann/json.hpp>

#include "app/commands.h"
#include "engine/instruction.h"
#include "sim/region_codes.h"

namespace toponav::app {

int cmd_parse(const ParseArgs& a) {
  const engine::InstructionGoal g = engine::parse_instruction(a.instruction);
  nlohmann::json j;
  j["instruction"] = a.instruction;
  j["room"] = g.room ? nlohmann::json(std::string(1, g.room)) : nlohmann::json(nullptr);
  j["room_name"] = g.room ? nlohmann::json(std::string(sim::region_code_name(g.room))) : nlohmann::json(nullptr);
  j["object"] = g.object.empty() ? nlohmann::json(nullptr) : nlohmann::json(g.object);
  std::printf("%s\n", j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace).c_str());
  return 0;
}

}  // namespace toponav::app
