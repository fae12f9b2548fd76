#include "engine/instruction.h"

#include <algorithm>
#include <cctype>
#include <set>
#include <unordered_map>
#include <unordered_set>

#include "sim/error.h"
#include "sim/region_codes.h"
#include "sim/rng.h"

namespace toponav::engine {
namespace {

// ---- lexicon ----------------------------------------------------------------------------------
// `render` phrases are what generated instructions say; `extra` phrases are only understood, as
// people write them (REVERIE). Every phrase is lower case, words separated by single spaces.

struct RoomWords {
  char code;
  std::vector<std::string> render;
  std::vector<std::string> extra;
};

const std::vector<RoomWords>& room_table() {
  static const std::vector<RoomWords> t = {
      {'a', {"bathroom", "washroom", "restroom", "powder room", "guest bathroom"},
       // A powder room / half bath has a toilet and a sink: MP3D's bathroom, not its toilet.
       {"bath", "bath room", "master bath", "master bathroom", "ensuite", "en suite", "half bath",
        "half bathroom", "shower room", "rest room", "wash room", "bathroom suite", "ensuite bathroom"}},
      {'b', {"bedroom", "master bedroom", "guest room", "guest bedroom", "sleeping room"},
       {"bed room", "kids room", "kid s room", "children s room", "nursery", "master suite",
        "bunk room", "spare bedroom", "guestroom"}},
      {'c', {"closet", "walk in closet", "linen closet", "storage closet", "coat closet"},
       {"walkin closet", "walk in wardrobe", "dressing room", "pantry", "wardrobe room"}},
      {'d', {"dining room", "dining area", "breakfast room", "eating area"},
       {"dining hall", "dinner room", "breakfast area", "dining"}},
      {'e', {"entryway", "foyer", "entrance hall", "lobby", "entry"},
       {"entrance", "entry way", "entry hall", "front hall", "vestibule", "reception",
        "reception area", "entrance area", "entry area", "front entrance", "main entrance",
        "entrance way", "entranceway"}},
      {'f', {"family room", "den", "family area"}, {"family", "family lounge"}},
      {'g', {"garage", "carport"}, {"car port"}},
      {'h', {"hallway", "hall", "corridor", "passageway"},
       {"hall way", "passage", "landing", "stair landing", "walkway", "hallway area"}},
      {'i', {"library", "reading room"}, {"book room"}},
      {'j', {"laundry room", "laundry", "mudroom", "laundry area"}, {"mud room", "laundromat"}},
      {'k', {"kitchen", "kitchenette", "cooking area"}, {"galley", "kitchen area"}},
      {'l', {"living room", "sitting room", "parlor", "front room", "living area"},
       {"parlour", "drawing room", "great room", "living space", "living"}},
      {'m', {"meeting room", "conference room", "boardroom"},
       {"board room", "conference area", "meeting area", "conference"}},
      {'n', {"lounge", "lounge area", "lounging area", "sitting area", "seating area"},
       {"lounge room", "lounging room", "relaxation room", "rest area"}},
      {'o', {"office", "study", "home office", "workroom"},
       {"study room", "computer room", "office room", "work room", "office area"}},
      {'p', {"porch", "patio", "deck", "terrace", "veranda"},
       {"verandah", "driveway", "front porch", "back porch", "sun deck", "pool deck",
        "courtyard", "porch area", "patio area", "deck area", "terrace area"}},
      {'r', {"rec room", "game room", "recreation room", "playroom", "billiard room"},
       {"games room", "play room", "pool room", "billiards room", "rumpus room", "gaming room",
        "game area", "recreational room", "entertainment room", "rec area", "recreation area"}},
      {'s', {"stairs", "staircase", "stairway", "stairwell"},
       {"stair", "steps", "flight of stairs", "stair case", "stair way", "stair well", "stairs area"}},
      // Bare "toilet" (and "tv" of 'v') is mostly the object; it names the room only after "go to
      // the" and alike, when the sentence names no other room.
      {'t', {"toilet room", "wc", "water closet", "lavatory"}, {"toilet", "loo", "toilet area"}},
      {'u', {"utility room", "tool room", "storage room", "boiler room", "workshop"},
       {"toolroom", "storeroom", "store room", "furnace room", "mechanical room", "electrical room",
        "utility closet", "utility area", "storage area", "utility"}},
      {'v', {"tv room", "media room", "home theater", "television room", "screening room"},
       {"theater", "theatre", "home theatre", "movie room", "cinema", "cinema room", "theater room",
        "tv area", "television area", "media area", "theater area", "tv lounge", "tv"}},
      {'w', {"gym", "workout room", "exercise room", "fitness room"},
       {"fitness center", "fitness centre", "fitness area", "workout area", "exercise area",
        "weight room", "home gym", "gymnasium", "fitness"}},
      {'x', {"garden", "yard", "backyard", "lawn"},
       {"back yard", "front yard", "outdoors", "outdoor area", "garden area", "pool area",
        "swimming pool"}},
      {'y', {"balcony", "balcony area", "upper deck"}, {"loggia", "roof terrace", "rooftop terrace"}},
      {'z', {"spare room", "other room", "extra room", "multipurpose room"},
       {"unused room", "bonus room", "hobby room", "craft room", "sewing room", "music room",
        "sunroom", "sun room", "piano room", "art room"}},
      {'B', {"bar", "bar area", "wet bar", "home bar"}, {"bar room", "wine bar", "pub"}},
      {'C', {"classroom", "lecture room", "class room"}, {"school room", "lecture hall", "schoolroom"}},
      {'D', {"dining booth", "breakfast nook", "booth"}, {"dining nook", "nook", "eating nook"}},
      {'S', {"spa", "sauna", "steam room", "spa room"},
       {"massage room", "spa area", "sauna room", "jacuzzi room", "hot tub room"}},
  };
  return t;
}

struct ObjectWords {
  std::string cls;
  std::vector<std::string> render;  //!< the class name first
  std::vector<std::string> extra;
};

// Classes of sim/furniture.cpp room_furniture(). Synonyms that begin with a room word ("kitchen
// island", "office chair") are kept only where they are the object's usual name: they hide that
// room word from the room search.
const std::vector<ObjectWords>& object_table() {
  static const std::vector<ObjectWords> t = {
      {"armchair", {"armchair", "arm chair", "easy chair"}, {"recliner", "lounge chair"}},
      {"bar counter", {"bar counter", "bar top"}, {}},
      {"bathtub", {"bathtub", "tub", "bath tub"}, {"soaking tub"}},
      {"bed", {"bed", "double bed"}, {"single bed", "queen bed", "king bed", "bunk bed"}},
      {"bench", {"bench", "wooden bench"}, {}},
      {"bookshelf", {"bookshelf", "bookcase", "book shelf"}, {"bookshelves", "book case"}},
      {"cabinet", {"cabinet", "cupboard", "sideboard"}, {"cupboards", "credenza"}},
      {"car", {"car", "vehicle"}, {"automobile"}},
      {"chair", {"chair", "seat"}, {"dining chair", "side chair"}},
      {"child chair", {"child chair", "kids chair", "children chair"}, {"kid chair", "small chair"}},
      {"children table", {"children table", "kids table", "child table"}, {"kid table", "play table"}},
      {"clothes rack", {"clothes rack", "clothes rail", "garment rack"}, {"clothing rack", "hanging rack"}},
      {"coat rack", {"coat rack", "coat stand", "coat hanger"}, {"hat stand"}},
      {"coffee table", {"coffee table", "cocktail table"}, {"center table", "centre table"}},
      {"conference table", {"conference table", "meeting table", "boardroom table"}, {}},
      {"console table", {"console table", "hall table", "console"}, {"entry table"}},
      {"corner sofa", {"corner sofa", "sectional", "sectional sofa"}, {"l-shaped sofa", "corner couch", "sectional couch"}},
      {"counter", {"counter", "countertop", "worktop"}, {"counter top"}},
      {"desk", {"desk", "writing desk"}, {"computer desk", "work desk"}},
      {"dining table", {"dining table", "dinner table"}, {}},
      {"dryer", {"dryer", "tumble dryer", "clothes dryer"}, {"drier"}},
      {"filing cabinet", {"filing cabinet", "file cabinet"}, {}},
      {"fireplace", {"fireplace", "fire place", "hearth"}, {"mantel", "mantelpiece", "chimney piece"}},
      {"floor lamp", {"floor lamp", "standing lamp", "lamp"}, {"lamp stand", "standard lamp"}},
      {"fridge", {"fridge", "refrigerator"}, {"freezer"}},
      {"hot tub", {"hot tub", "jacuzzi", "whirlpool"}, {"spa tub"}},
      {"kitchen island", {"kitchen island", "island"}, {}},
      {"nightstand", {"nightstand", "night stand", "bedside table"}, {"night table", "bedside cabinet"}},
      {"office chair", {"office chair", "desk chair", "swivel chair"}, {"computer chair"}},
      {"outdoor table", {"outdoor table", "patio table", "garden table"}, {"picnic table"}},
      {"piano", {"piano", "upright piano"}, {"pianoforte"}},
      {"plant", {"plant", "potted plant", "houseplant"}, {"house plant", "flower pot", "flowerpot", "planter"}},
      {"pool table", {"pool table", "billiard table", "snooker table"}, {"billiards table"}},
      {"printer table", {"printer table", "printer stand"}, {"printer"}},
      {"rack", {"rack", "weight rack", "storage rack"}, {"dumbbell rack"}},
      {"round table", {"round table", "side table"}, {"circular table", "end table"}},
      {"rug", {"rug", "carpet", "area rug"}, {"oriental rug", "round carpet"}},
      {"sauna bench", {"sauna bench"}, {"spa bench"}},
      {"shelf", {"shelf", "shelves", "shelving unit"}, {"shelving"}},
      {"shoe cabinet", {"shoe cabinet", "shoe rack", "shoe cupboard"}, {"shoe shelf"}},
      {"shower", {"shower", "shower stall"}, {"shower cubicle"}},
      {"sink", {"sink", "basin", "washbasin"}, {"wash basin", "hand basin"}},
      {"sofa", {"sofa", "couch", "settee"}, {"loveseat", "love seat"}},
      {"speaker", {"speaker", "loudspeaker"}, {"speakers", "sound system", "subwoofer"}},
      {"stool", {"stool", "bar stool"}, {"barstool"}},
      {"stove", {"stove", "oven", "cooker"}, {"cooktop", "stovetop"}},
      {"toilet", {"toilet", "commode"}, {"toilet bowl", "toilet seat"}},
      {"towel rack", {"towel rack", "towel rail", "towel bar"}, {"towel holder", "towel hanger"}},
      {"treadmill", {"treadmill", "running machine"}, {}},
      {"utility sink", {"utility sink", "laundry sink", "slop sink"}, {"laundry tub", "utility tub"}},
      {"tv", {"tv", "television", "tv set"}, {"flat screen", "flatscreen", "tv screen"}},
      {"wardrobe", {"wardrobe", "armoire"}, {}},
      {"washing machine", {"washing machine", "washer"}, {"clothes washer"}},
      {"water heater", {"water heater", "boiler", "hot water tank"}, {"water tank"}},
      {"weight bench", {"weight bench", "lifting bench"}, {"exercise bench", "workout bench"}},
      {"whiteboard", {"whiteboard", "white board"}, {"dry erase board"}},
      {"workbench", {"workbench", "work bench", "tool bench"}, {"work table"}},
  };
  return t;
}

// Phrases that contain a room word but name neither a room nor a known object.
const std::vector<std::string>& ignored_phrases() {
  static const std::vector<std::string> t = {"grab bar", "soap bar", "bar of soap", "candy bar",
                                             "family photo", "family picture", "family portrait"};
  return t;
}

const std::vector<std::string>& area_template_list() {
  static const std::vector<std::string> t = {
      "go to the {room}",          "find the {room}",
      "head to {a_room}",          "walk to the {room}",
      "take me to the {room}",     "navigate to the {room}",
      "please go to the {room}",   "find {a_room} and stop there",
      "go into the {room} and wait", "make your way to the {room}",
      "head over to the {room}",   "walk into the {room} and stop",
      "enter the {room}",          "look for {a_room}",
      "proceed to the {room}",     "can you go to the {room}",
      "search for the {room}",     "i need you in the {room}",
  };
  return t;
}

const std::vector<std::string>& object_template_list() {
  static const std::vector<std::string> t = {
      "go to the {room} and find the {object}",     "in the {room}, look for the {object}",
      "find the {object} in the {room}",            "go to the {room} and clean the {object}",
      "walk into the {room} and wipe the {object}", "head to the {room} and check the {object}",
      "take me to the {object} in the {room}",      "go to {a_room} and stand by the {object}",
      "the {object} in the {room} needs cleaning",  "locate the {object} in the {room}",
      "go to the {room} and dust the {object}",     "enter the {room} and go to the {object}",
      "go into the {room} and look at the {object}", "find {an_object} in the {room}",
  };
  return t;
}

// ---- text normalisation -----------------------------------------------------------------------

// Lower-case words of letters and digits; apostrophes split ("bedroom's" → "bedroom s"), commas
// are kept as a token because they end a clause.
std::vector<std::string> words_of(std::string_view text) {
  std::vector<std::string> out;
  std::string w;
  auto flush = [&] {
    if (!w.empty()) out.push_back(w);
    w.clear();
  };
  for (char ch : text) {
    const unsigned char c = static_cast<unsigned char>(ch);
    if (std::isalnum(c)) {
      w += static_cast<char>(std::tolower(c));
    } else {
      flush();
      if (ch == ',' || ch == ';' || ch == '.') out.push_back(",");
    }
  }
  flush();
  return out;
}

std::vector<std::string> split_words(const std::string& phrase) {
  std::vector<std::string> out;
  std::string w;
  for (char c : phrase) {
    if (c == ' ') {
      if (!w.empty()) out.push_back(w);
      w.clear();
    } else {
      w += c;
    }
  }
  if (!w.empty()) out.push_back(w);
  return out;
}

// True when one insertion, deletion, substitution or swap of neighbours turns `a` into `b`.
bool one_edit_apart(const std::string& a, const std::string& b) {
  if (a == b) return false;
  const std::string& s = a.size() <= b.size() ? a : b;  // shorter
  const std::string& l = a.size() <= b.size() ? b : a;
  if (l.size() - s.size() > 1) return false;
  size_t i = 0;
  while (i < s.size() && s[i] == l[i]) ++i;
  if (s.size() == l.size()) {
    if (s.compare(i + 1, std::string::npos, l, i + 1) == 0) return true;  // substitution
    return i + 1 < s.size() && s[i] == l[i + 1] && s[i + 1] == l[i] &&
           s.compare(i + 2, std::string::npos, l, i + 2) == 0;  // swap
  }
  return s.compare(i, std::string::npos, l, i + 1) == 0;  // insertion
}

// ---- phrase index -----------------------------------------------------------------------------

enum class Kind { kRoom, kObject, kIgnore };

struct Phrase {
  std::vector<std::string> words;
  Kind kind;
  char code = 0;    // kRoom
  std::string cls;  // kObject
};

struct Lexicon {
  std::unordered_map<std::string, std::vector<Phrase>> by_first;  // longest first
  std::unordered_set<std::string> vocab;
  std::vector<std::string> fuzzy_targets;  // vocab words of ≥ 5 letters

  Lexicon() {
    auto add = [&](const std::string& text, Kind kind, char code, const std::string& cls) {
      Phrase p{split_words(text), kind, code, cls};
      for (const auto& w : p.words) vocab.insert(w);
      by_first[p.words.front()].push_back(std::move(p));
    };
    for (const auto& r : room_table()) {
      for (const auto& s : r.render) add(s, Kind::kRoom, r.code, "");
      for (const auto& s : r.extra) add(s, Kind::kRoom, r.code, "");
    }
    for (const auto& o : object_table()) {
      for (const auto& s : o.render) add(s, Kind::kObject, 0, o.cls);
      for (const auto& s : o.extra) add(s, Kind::kObject, 0, o.cls);
    }
    for (const auto& s : ignored_phrases()) add(s, Kind::kIgnore, 0, "");
    for (auto& [first, list] : by_first)
      std::stable_sort(list.begin(), list.end(),
                       [](const Phrase& a, const Phrase& b) { return a.words.size() > b.words.size(); });
    for (const auto& w : vocab)
      if (w.size() >= 5) fuzzy_targets.push_back(w);
    std::sort(fuzzy_targets.begin(), fuzzy_targets.end());
  }
};

const Lexicon& lexicon() {
  static const Lexicon lex;
  return lex;
}

// Real words one edit away from a lexicon word ("closer" ~ "closet", "garbage" ~ "garage"):
// never corrected.
const std::unordered_set<std::string>& not_typos() {
  static const std::unordered_set<std::string> s = {
      "closer", "closed", "closes", "closest", "stains",  "giving", "diving",  "liking",
      "lining", "mining", "loving", "beside",  "setting", "heated", "pastry",  "garbage",
      "sturdy", "officer", "lounger", "seated", "dinner"};
  return s;
}

// The lexicon word a written word stands for: itself, its singular, or a one-edit correction
// (words of ≥ 6 letters, when exactly one lexicon word is that close).
std::string canonical_word(const std::string& w) {
  const Lexicon& lex = lexicon();
  if (lex.vocab.count(w)) return w;
  const size_t n = w.size();
  if (n > 4 && w.compare(n - 3, 3, "ies") == 0 && lex.vocab.count(w.substr(0, n - 3) + "y"))
    return w.substr(0, n - 3) + "y";
  if (n > 3 && w.compare(n - 2, 2, "es") == 0 && lex.vocab.count(w.substr(0, n - 2))) return w.substr(0, n - 2);
  if (n > 2 && w.back() == 's' && lex.vocab.count(w.substr(0, n - 1))) return w.substr(0, n - 1);
  if (n < 6 || not_typos().count(w)) return w;
  std::string found;
  for (const auto& t : lex.fuzzy_targets) {
    if (!one_edit_apart(w, t)) continue;
    if (!found.empty()) return w;  // ambiguous: leave it
    found = t;
  }
  return found.empty() ? w : found;
}

// Words as written (for the little words that carry cues) and as lexicon words (for matching
// phrases), index for index: a correction such as "leading" → "reading" must not hide a cue.
struct Tokens {
  std::vector<std::string> raw;
  std::vector<std::string> canon;
};

// "familyroom" → "family room" when the head is a lexicon word; false when `w` is no such compound.
bool split_glued(const std::string& w, Tokens& out) {
  for (const std::string tail : {"rooms", "room", "area"}) {
    if (w.size() <= tail.size() + 2 || w.compare(w.size() - tail.size(), tail.size(), tail) != 0) continue;
    const std::string head = canonical_word(w.substr(0, w.size() - tail.size()));
    if (!lexicon().vocab.count(head)) continue;
    for (const std::string& part : {head, tail == "rooms" ? std::string("room") : tail}) {
      out.raw.push_back(part);
      out.canon.push_back(part);
    }
    return true;
  }
  return false;
}

Tokens tokens_of(std::string_view text) {
  Tokens out;
  for (const std::string& w : words_of(text)) {
    const std::string c = w == "," ? w : canonical_word(w);
    if (!lexicon().vocab.count(c) && split_glued(w, out)) continue;
    out.raw.push_back(w);
    out.canon.push_back(c);
  }
  return out;
}

// ---- mentions ---------------------------------------------------------------------------------

enum class Cue { kNone, kDestination, kLandmark };

struct Mention {
  int begin = 0, end = 0;  // token range [begin, end)
  char room = 0;           // room code, 0 when this is an object only
  std::string object;      // object class, "" when this is a room only
  Cue cue = Cue::kNone;
  bool modifier = false;   // "hall" in "hall bathroom": not the head of the noun phrase
  bool strong = false;     // the destination word is a motion word ("to", "into"), not "in"
};

// Longest phrase at each position; a room and an object of the same length ("toilet") give one
// mention carrying both, decided later by its cue.
std::vector<Mention> find_mentions(const std::vector<std::string>& tok) {
  const Lexicon& lex = lexicon();
  std::vector<Mention> out;
  for (int i = 0; i < static_cast<int>(tok.size());) {
    auto it = lex.by_first.find(tok[i]);
    size_t best = 0;
    Mention m;
    bool ignore = false;
    if (it != lex.by_first.end()) {
      for (const Phrase& p : it->second) {
        if (p.words.size() < best) break;
        if (i + p.words.size() > tok.size()) continue;
        if (!std::equal(p.words.begin(), p.words.end(), tok.begin() + i)) continue;
        if (best == 0) best = p.words.size();
        if (p.kind == Kind::kIgnore) ignore = true;
        if (p.kind == Kind::kRoom && !m.room) m.room = p.code;
        if (p.kind == Kind::kObject && m.object.empty()) m.object = p.cls;
      }
    }
    if (best == 0) {
      ++i;
      continue;
    }
    m.begin = i;
    m.end = i + static_cast<int>(best);
    if (!ignore) out.push_back(m);
    i = m.end;
  }
  return out;
}

bool in(const std::string& w, std::initializer_list<const char*> set) {
  for (const char* s : set)
    if (w == s) return true;
  return false;
}

// What the words before a mention say about it: a destination ("go to the", "into", "enter"),
// a landmark ("next to the", "out of the", "up the", "with a"), or nothing.
// `strong` tells a motion word ("to", "into", "enter") from a place word ("in", "inside").
Cue cue_before(const std::vector<std::string>& tok, int begin, int stop, bool* strong) {
  *strong = false;
  for (int i = begin - 1; i >= std::max(stop, begin - 5); --i) {
    const std::string& w = tok[i];
    if (w == "," || w == "and" || w == "then") return Cue::kNone;
    if (w == "to") {
      const std::string prev = i > 0 ? tok[i - 1] : "";
      if (in(prev, {"next", "close", "closer", "closest", "nearest", "nearer", "adjacent", "attached",
                    "connected", "connecting", "leading", "leads", "lead", "opposite", "due", "way",
                    "parallel", "entrance", "door", "right", "left"}))
        return Cue::kLandmark;
      *strong = true;
      return Cue::kDestination;
    }
    if (w == "next" && (i + 1 >= begin || tok[i + 1] != "to")) continue;  // "the next bedroom"
    if (in(w, {"into", "enter", "entering", "in", "inside", "within", "reach", "find", "locate",
               "toward", "towards"})) {
      *strong = in(w, {"into", "enter", "entering", "reach"});
      return Cue::kDestination;
    }
    if (in(w, {"next", "near", "nearest", "closest", "closer", "beside", "besides", "by", "across",
               "opposite", "from", "out", "off", "past", "through", "thru", "via", "outside", "between",
               "behind", "above", "below", "under", "beneath", "over", "against", "facing", "around",
               "of", "with", "has", "have", "having", "adjacent", "attached", "connected",
               "connecting", "connects", "adjoining", "adjoins", "leading", "leads", "overlooking",
               "overlooks", "exit", "exiting", "leave", "leaving", "up", "down", "along", "beyond",
               "after", "before", "farthest", "furthest", "further", "than", "where", "like", "use",
               "using", "climb", "ascend", "descend", "pass", "passing", "cross", "crossing"}))
      return Cue::kLandmark;
  }
  return Cue::kNone;
}

// Marks landmarks and noun-phrase modifiers; resolves mentions that are both a room and an
// object ("toilet"): a room only right after a destination word, and only when the sentence
// names no other room but as a landmark ("go to the tv and move the stool near the entrance").
void classify(const std::vector<std::string>& tok, std::vector<Mention>& ms) {
  for (size_t k = 0; k < ms.size(); ++k)
    ms[k].cue = cue_before(tok, ms[k].begin, k > 0 ? ms[k - 1].end : 0, &ms[k].strong);
  bool other_room = false;
  for (const Mention& m : ms) other_room = other_room || (m.room && m.object.empty() && m.cue != Cue::kLandmark);
  for (size_t k = 0; k < ms.size(); ++k) {
    Mention& m = ms[k];
    if (!m.room || m.object.empty()) continue;
    const int stop = k > 0 ? ms[k - 1].end : 0;
    int j = m.begin - 1;
    while (j >= stop && in(tok[j], {"the", "a", "an", "this", "that", "your", "my"})) --j;
    const bool dest = j >= stop && in(tok[j], {"to", "into", "enter", "inside", "in"});
    if (dest && !other_room)
      m.object.clear();
    else
      m.room = 0;
  }
  // "hall bathroom", "master bedroom s closet": the last room of adjacent rooms is the head and
  // takes over the cue of the first.
  for (size_t k = 0; k + 1 < ms.size(); ++k) {
    if (!ms[k].room || !ms[k + 1].room) continue;
    const int gap = ms[k + 1].begin - ms[k].end;
    const bool adjacent = gap == 0 || (gap == 1 && tok[ms[k].end] == "s");
    if (!adjacent) continue;
    ms[k].modifier = true;
    ms[k + 1].cue = ms[k].cue;
    ms[k + 1].strong = ms[k].strong;
  }
}

// The room named by the first words of an object mention ("kitchen" of "kitchen island"), or 0.
char room_prefix(const std::vector<std::string>& canon, const Mention& m) {
  const std::vector<std::string> head(canon.begin() + m.begin, canon.begin() + m.end - 1);
  for (const Mention& r : find_mentions(head))
    if (r.begin == 0 && r.room && r.object.empty()) return r.room;
  return 0;
}

// Index of the first token of the first action clause: clauses are split at "and", "then" and
// commas, and a clause after the first one continues the way ("and into the bedroom", "then
// turn left") when it starts with a motion word.
int navigation_end(const std::vector<std::string>& tok) {
  const int n = static_cast<int>(tok.size());
  for (int i = 0; i < n; ++i) {
    if (tok[i] != "and" && tok[i] != "then" && tok[i] != ",") continue;
    int j = i + 1;
    while (j < n && (tok[j] == "and" || tok[j] == "then" || tok[j] == ",")) ++j;
    if (j >= n) return n;
    const std::string& w = tok[j];
    const bool turn = w == "turn" && j + 1 < n && in(tok[j + 1], {"left", "right", "around"});
    if (!turn && !in(w, {"go", "walk", "head", "enter", "into", "to", "down", "up", "through", "past",
                         "continue", "proceed", "leave", "exit", "cross", "climb", "keep", "follow",
                         "come", "across", "along"}))
      return i;
    i = j - 1;
  }
  return n;
}

std::string article_for(const std::string& phrase) {
  static const std::set<std::string> mass = {"stairs", "steps", "laundry"};
  const std::vector<std::string> w = split_words(phrase);
  if (!w.empty() && mass.count(w.back())) return "the";
  const char c = phrase.empty() ? 'x' : phrase[0];
  const bool vowel = std::string("aeio").find(c) != std::string::npos ||
                     (c == 'u' && phrase.rfind("uti", 0) != 0 && phrase.rfind("use", 0) != 0);
  return vowel ? "an" : "a";
}

void replace_all(std::string& s, const std::string& from, const std::string& to) {
  for (size_t p = s.find(from); p != std::string::npos; p = s.find(from, p + to.size())) s.replace(p, from.size(), to);
}

const std::vector<std::string> kNone;

}  // namespace

const std::vector<std::string>& room_synonyms(char code) {
  for (const auto& r : room_table())
    if (r.code == code) return r.render;
  return kNone;
}

const std::vector<std::string>& object_synonyms(const std::string& cls) {
  for (const auto& o : object_table())
    if (o.cls == cls) return o.render;
  return kNone;
}

std::vector<std::string> object_classes() {
  std::vector<std::string> out;
  for (const auto& o : object_table()) out.push_back(o.cls);
  std::sort(out.begin(), out.end());
  return out;
}

const std::vector<std::string>& area_templates() { return area_template_list(); }
const std::vector<std::string>& object_templates() { return object_template_list(); }

std::string fill_template(const std::string& tmpl, const std::string& room_phrase, const std::string& object_phrase) {
  std::string s = tmpl;
  replace_all(s, "{a_room}", article_for(room_phrase) + " " + room_phrase);
  replace_all(s, "{room}", room_phrase);
  replace_all(s, "{an_object}", article_for(object_phrase) + " " + object_phrase);
  replace_all(s, "{object}", object_phrase);
  if (!s.empty()) s[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(s[0])));
  return s;
}

std::string render_instruction(char room, const std::string& object_cls, uint64_t seed) {
  const auto& rooms = room_synonyms(room);
  if (rooms.empty()) throw sim::Error("instruction", std::string("no words for room code '") + room + "'");
  sim::Rng rng(seed);
  if (object_cls.empty()) {
    const auto& t = area_templates();
    const std::string& tmpl = t[rng.range(0, static_cast<int>(t.size()) - 1)];
    return fill_template(tmpl, rooms[rng.range(0, static_cast<int>(rooms.size()) - 1)]);
  }
  const auto& objects = object_synonyms(object_cls);
  if (objects.empty()) throw sim::Error("instruction", "no words for object class '" + object_cls + "'");
  const auto& t = object_templates();
  const std::string& tmpl = t[rng.range(0, static_cast<int>(t.size()) - 1)];
  const std::string& r = rooms[rng.range(0, static_cast<int>(rooms.size()) - 1)];
  return fill_template(tmpl, r, objects[rng.range(0, static_cast<int>(objects.size()) - 1)]);
}

InstructionGoal parse_instruction(std::string_view text) {
  const Tokens words = tokens_of(text);
  const std::vector<std::string>& tok = words.raw;
  std::vector<Mention> ms = find_mentions(words.canon);
  classify(tok, ms);

  InstructionGoal goal;
  const int n = static_cast<int>(ms.size());
  // "walk into the corridor, then into the bedroom": the last room reached by a motion word
  // ("to", "into", "enter") before the first action clause is the goal.
  const int nav_end = navigation_end(tok);
  int goal_mention = -1;
  for (int k = 0; k < n && ms[k].begin < nav_end; ++k)
    if (ms[k].room && !ms[k].modifier && ms[k].cue == Cue::kDestination && ms[k].strong) goal_mention = k;
  for (int k = 0; k < n && goal_mention < 0; ++k)
    if (ms[k].room && !ms[k].modifier && ms[k].cue != Cue::kLandmark) goal_mention = k;
  // Only landmarks named ("go up the stairs and ..."): the first of them is the best guess.
  for (int k = 0; k < n && goal_mention < 0; ++k)
    if (ms[k].room && !ms[k].modifier) goal_mention = k;
  if (goal_mention >= 0) goal.room = ms[goal_mention].room;
  // No room named, but an object named after one ("clean the kitchen island").
  for (int k = 0; k < n && !goal.room; ++k)
    if (!ms[k].object.empty() && !ms[k].room) goal.room = room_prefix(words.canon, ms[k]);

  // The target comes after the room clause ("go to the X with a sink and clean the mirror"):
  // when such a clause exists, only objects after it count.
  int boundary = -1;
  if (goal_mention >= 0)
    for (int i = ms[goal_mention].end; i < static_cast<int>(tok.size()) && boundary < 0; ++i)
      if (tok[i] == "and" || tok[i] == "," || tok[i] == "then") boundary = i;
  for (const Mention& m : ms) {
    if (m.object.empty() || m.room) continue;
    if (boundary >= 0 && m.begin < boundary) continue;
    goal.object = m.object;
    break;
  }
  return goal;
}

ParserReport evaluate_room_parser(const std::vector<Episode>& episodes, const TrueRoomFn& true_room) {
  ParserReport r;
  for (const Episode& e : episodes) {
    const char truth = e.path.empty() ? 0 : true_room(e.scan, e.path.back());
    for (const std::string& text : e.instructions) {
      if (!truth) {
        ++r.unlabelled;
        continue;
      }
      const char parsed = parse_instruction(text).room;
      ++r.instructions;
      auto& pc = r.per_code[truth];
      ++pc.second;
      if (!parsed) ++r.no_room;
      if (parsed == truth) {
        ++r.correct;
        ++pc.first;
      } else {
        ++r.confusion[{truth, parsed}];
      }
    }
  }
  return r;
}

}  // namespace toponav::engine
