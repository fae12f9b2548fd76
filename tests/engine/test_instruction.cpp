// Instruction templates, the seeded renderer and the parser (templates and people's sentences).
#include <gtest/gtest.h>

#include <set>

#include "engine/instruction.h"
#include "sim/error.h"
#include "sim/furniture/placement.h"
#include "sim/region_codes.h"
#include "tests/sim/furniture_fixture.h"

using namespace toponav;
using engine::parse_instruction;

namespace {

// Codes the generator builds (DESIGN.md: every code with ≥ 1 % share in the real data).
const std::string kGeneratedCodes = "abcdefghjklmnoprstuvwyzS";

std::string show(const engine::InstructionGoal& g) {
  return std::string("room '") + (g.room ? std::string(1, g.room) : "none") + "', object '" + g.object + "'";
}

}  // namespace

TEST(Instruction, EnoughTemplatesAndSynonyms) {
  EXPECT_GE(engine::area_templates().size() + engine::object_templates().size(), 20u);
  for (char c : kGeneratedCodes) EXPECT_GE(engine::room_synonyms(c).size(), 2u) << c;
  for (const sim::RegionCode& rc : sim::kRegionCodes) {
    if (rc.code == 'Z') continue;
    EXPECT_FALSE(engine::room_synonyms(rc.code).empty()) << rc.code;
  }
  EXPECT_TRUE(engine::room_synonyms('Z').empty());
  EXPECT_TRUE(engine::room_synonyms('q').empty());
}

TEST(Instruction, KnowsEveryFurnitureClass) {
  const std::vector<std::string> known = engine::object_classes();
  const std::set<std::string> classes(known.begin(), known.end());
  for (const sim::RegionCode& rc : sim::kRegionCodes) {
    const sim::RoomFurniture& f = sim::room_furniture(test::shipped_furniture_table(), rc.code);
    for (const auto* list : {&f.required, &f.optional})
      for (const sim::FurnitureSpec& spec : *list) {
        EXPECT_TRUE(classes.count(spec.cls)) << spec.cls;
        EXPECT_FALSE(engine::object_synonyms(spec.cls).empty()) << spec.cls;
        EXPECT_EQ(engine::object_synonyms(spec.cls).front(), spec.cls);
      }
  }
}

TEST(Instruction, ParsesEveryAreaTemplateAndRoomSynonym) {
  for (const sim::RegionCode& rc : sim::kRegionCodes)
    for (const std::string& room : engine::room_synonyms(rc.code))
      for (const std::string& t : engine::area_templates()) {
        const std::string text = engine::fill_template(t, room);
        const engine::InstructionGoal g = parse_instruction(text);
        EXPECT_EQ(g.room, rc.code) << text << " -> " << show(g);
        EXPECT_EQ(g.object, "") << text << " -> " << show(g);
      }
}

TEST(Instruction, ParsesEveryObjectTemplateRoomAndObjectSynonym) {
  int checked = 0;
  for (const sim::RegionCode& rc : sim::kRegionCodes)
    for (const std::string& room : engine::room_synonyms(rc.code))
      for (const std::string& cls : engine::object_classes())
        for (const std::string& object : engine::object_synonyms(cls))
          for (const std::string& t : engine::object_templates()) {
            const std::string text = engine::fill_template(t, room, object);
            const engine::InstructionGoal g = parse_instruction(text);
            ++checked;
            if (g.room != rc.code || g.object != cls) {
              ADD_FAILURE() << text << " -> " << show(g) << ", expected '" << rc.code << "', '" << cls << "'";
              return;  // one clear failure beats thousands
            }
          }
  EXPECT_GT(checked, 10000);
}

TEST(Instruction, FillTemplateArticlesAndCapital) {
  EXPECT_EQ(engine::fill_template("head to {a_room}", "office"), "Head to an office");
  EXPECT_EQ(engine::fill_template("head to {a_room}", "kitchen"), "Head to a kitchen");
  EXPECT_EQ(engine::fill_template("head to {a_room}", "utility room"), "Head to a utility room");
  EXPECT_EQ(engine::fill_template("head to {a_room}", "stairs"), "Head to the stairs");
  EXPECT_EQ(engine::fill_template("find {an_object} in the {room}", "bedroom", "armchair"),
            "Find an armchair in the bedroom");
}

TEST(Instruction, RenderIsSeededAndParsesBack) {
  std::set<std::string> texts;
  for (uint64_t seed = 0; seed < 200; ++seed) {
    const std::string a = engine::render_instruction('k', "", seed);
    EXPECT_EQ(a, engine::render_instruction('k', "", seed));
    EXPECT_EQ(parse_instruction(a).room, 'k') << a;
    texts.insert(a);
    const std::string o = engine::render_instruction('a', "towel rack", seed);
    EXPECT_EQ(o, engine::render_instruction('a', "towel rack", seed));
    const engine::InstructionGoal g = parse_instruction(o);
    EXPECT_EQ(g.room, 'a') << o;
    EXPECT_EQ(g.object, "towel rack") << o;
  }
  EXPECT_GT(texts.size(), 20u);  // templates and synonyms both vary
  EXPECT_THROW(engine::render_instruction('Z', "", 1), sim::Error);
  EXPECT_THROW(engine::render_instruction('k', "spaceship", 1), sim::Error);
}

TEST(Instruction, ParsesHowPeopleWrite) {
  struct Case {
    const char* text;
    char room;
    const char* object;
  };
  const Case cases[] = {
      {"Go to the bathroom on the second floor and clean the sink", 'a', "sink"},
      {"Walk into the family room and wipe the lamp", 'f', "floor lamp"},
      {"Go to the master bedroom and make the bed", 'b', "bed"},
      {"Head into the powder room and check the toilet", 'a', "toilet"},
      {"go to the washroom", 'a', ""},
      {"Go to the lounge area and sit on the couch", 'n', "sofa"},
      {"Go to the foyer and take the coat from the coat rack", 'e', "coat rack"},
      {"Go to the den and turn on the TV.", 'f', "tv"},
      {"Go to the study and sit at the desk", 'o', "desk"},
      {"Go out on the deck and water the plant", 'p', "plant"},
      {"Go to the laundry and get the clothes out of the dryer", 'j', "dryer"},
      {"Walk down the hall to the bathrom and clean the mirror", 'a', ""},    // typo
      {"Go up the stairway to the bedroom", 'b', ""},                        // stairs as a landmark
      {"Go to the stairway and dust the railing", 's', ""},
      {"Exit the kitchen and go into the dining room, then wipe the dining table", 'd', "dining table"},
      {"Go to the bedrooms on level 2", 'b', ""},                            // plural
      {"Go to the livingroom and fluff the pillows on the sofa", 'l', "sofa"},  // glued
      {"Go to the FAMILYROOM on level 1 and clean the sofa closest to the entrance", 'f', "sofa"},
      {"Go to the kitchen next to the dining room and open the fridge", 'k', "fridge"},
      {"Go to the bathroom attached to the master bedroom and close the shower curtain", 'a', "shower"},
      {"Go to the hall bathroom", 'a', ""},
      {"Go to the master bedroom's closet and bring me the shoes", 'c', ""},
      {"Go through the living room into the kitchen and clean the stove", 'k', "stove"},
      {"Walk into the corridor, then into the second bedroom on the left and remove the picture", 'b', ""},
      {"Take the stairs down to the garage and wash the car", 'g', "car"},
      {"Go to the gym and run on the treadmill", 'w', "treadmill"},
      {"Go to the toilet", 't', ""},
      {"Go to the bathroom and flush the toilet", 'a', "toilet"},
      {"Go to the balcony off the bedroom", 'y', ""},
      {"Go to the dinning room and set the table", 'd', ""},
      {"Go to the spa and sit in the hot tub", 'S', "hot tub"},
      {"Bring me the towel from the bathroom", 'a', ""},
      {"Clean the kitchen island", 'k', "kitchen island"},
      {"Walk to the hallway beside the study and dust the console table", 'h', "console table"},
      {"Go to the bathroom with the blue tiles and take down the picture", 'a', ""},
      {"Walk past the kitchen and enter the pantry", 'c', ""},
      {"Go to the room with the piano", 0, "piano"},
  };
  for (const Case& c : cases) {
    const engine::InstructionGoal g = parse_instruction(c.text);
    EXPECT_EQ(g.room, c.room) << c.text << " -> " << show(g);
    EXPECT_EQ(g.object, c.object) << c.text << " -> " << show(g);
  }
}

TEST(Instruction, EvaluateRoomParserCountsPerCodeAndConfusion) {
  engine::Episode a;
  a.scan = "s";
  a.path = {"v0", "v1"};
  a.instructions = {"Go to the kitchen", "Find the bedroom", "Pick up the cushion"};
  engine::Episode b = a;
  b.path = {"v0", "v9"};  // unlabelled end
  const auto truth = [](const std::string& scan, const std::string& vp) -> char {
    return scan == "s" && vp == "v1" ? 'k' : 0;
  };
  const engine::ParserReport r = engine::evaluate_room_parser({a, b}, truth);
  EXPECT_EQ(r.instructions, 3);
  EXPECT_EQ(r.correct, 1);
  EXPECT_EQ(r.no_room, 1);
  EXPECT_EQ(r.unlabelled, 3);
  EXPECT_EQ(r.per_code.at('k'), std::make_pair(1, 3));
  EXPECT_EQ(r.confusion.at({'k', 'b'}), 1);
  EXPECT_EQ(r.confusion.at({'k', 0}), 1);
  EXPECT_NEAR(r.accuracy(), 100.0 / 3, 1e-9);
}
