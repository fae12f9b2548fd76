#pragma once
/// @file
/// @brief Instructions for room goals ("go to the kitchen") and object goals ("go to the bathroom
/// and find the towel rack"): templates with synonyms, a seeded renderer, and a parser that reads
/// the goal back from templates and from people's sentences (REVERIE style).
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "engine/episode.h"

namespace toponav::engine {

/// @brief What an instruction asks for.
struct InstructionGoal {
  char room = 0;       //!< MP3D code of the goal room type; 0 when the text names no known room
  std::string object;  //!< canonical object class (sim/furniture.cpp names); "" when none
};

/// @brief Phrases the renderer uses for room type `code`, most common first. Every one parses
/// back to `code`. Empty for codes no instruction should name (Z, junk) and unknown codes.
const std::vector<std::string>& room_synonyms(char code);

/// @brief Phrases for object class `cls`, the class name itself first. Every one parses back to
/// `cls`. Empty for a class the parser does not know.
const std::vector<std::string>& object_synonyms(const std::string& cls);

/// @brief Every object class the parser knows (canonical names, sorted): the furniture classes of
/// sim/furniture.cpp.
std::vector<std::string> object_classes();

/// @brief Room-goal templates. Placeholders: `{room}` (a room phrase after a written article),
/// `{a_room}` (a room phrase with "a"/"an", or "the" for plural phrases such as "stairs").
const std::vector<std::string>& area_templates();

/// @brief Object-goal templates: the room placeholders above plus `{object}` and `{an_object}`.
const std::vector<std::string>& object_templates();

/// @brief Fills a template's placeholders with the given phrases and capitalises the first letter.
std::string fill_template(const std::string& tmpl, const std::string& room_phrase,
                          const std::string& object_phrase = "");

/// @brief A deterministic instruction: the template and synonyms are drawn from sim::Rng(seed).
/// An empty `object_cls` gives a room-goal instruction.
/// @throws sim::Error for a room code without synonyms or an unknown object class
std::string render_instruction(char room, const std::string& object_cls, uint64_t seed);

/// @brief Reads the goal room type and target object class from an instruction.
///
/// The goal room is the last room reached by a motion word ("to", "into", "enter") before the
/// first action clause ("go into the hallway and into the bedroom and ..."), else the first room
/// mention that is not a landmark: mentions after "next to", "near", "across from", "out of",
/// "up the", "with"... are landmarks, and of adjacent mentions ("hall bathroom", "bedroom's
/// closet") the last is the head. Failing all, a landmark, then a room an object is named after
/// ("kitchen island"). The object is the first object mention after the room clause ("... and
/// clean the sink"), else the first one in the sentence. Copes with case, punctuation, plurals,
/// glued words ("familyroom") and one-letter typos in words of six letters or more ("bathrom").
InstructionGoal parse_instruction(std::string_view text);

/// @brief Goal-room accuracy of parse_instruction() on every instruction of `episodes`, against
/// the type of the room where each path ends.
struct ParserReport {
  int instructions = 0;   //!< scored instructions (a labelled last viewpoint)
  int correct = 0;
  int no_room = 0;        //!< instructions in which the parser found no room (all errors)
  int unlabelled = 0;     //!< skipped: the last viewpoint has no region label
  std::map<char, std::pair<int, int>> per_code;   //!< true code → (correct, total)
  std::map<std::pair<char, char>, int> confusion; //!< (true, parsed) → count, errors only; 0 = none
  double accuracy() const { return instructions ? 100.0 * correct / instructions : 0.0; }
};

/// @brief The true room code of (scan, viewpoint id); 0 when unlabelled.
using TrueRoomFn = std::function<char(const std::string& scan, const std::string& viewpoint)>;

/// @brief Scores the parser on every instruction of every episode (its first instruction and
/// the others alike).
ParserReport evaluate_room_parser(const std::vector<Episode>& episodes, const TrueRoomFn& true_room);

}  // namespace toponav::engine
