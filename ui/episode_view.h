#pragma once
/// @file
/// @brief What the panels draw: one step of one episode (a trace and an index into it) plus the
/// images the backend rendered for it, and the small UI state the panels read and write.
/// Panels only read the record; what they want done (a click on a candidate, a jump, a re-run)
/// they leave in UiState for the front end to carry out, so no panel runs agent logic.
#include <imgui.h>

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "engine/metrics.h"
#include "engine/outcome_diff.h"
#include "engine/trace.h"
#include "sim/building.h"
#include "ui/top_down_map.h"

namespace toponav::ui {

/// @brief An image uploaded by the backend (a GL texture in both front ends).
struct Texture {
  ImTextureID id = nullptr;
  int width = 0, height = 0;  //!< px
  bool valid() const { return id != nullptr && width > 0 && height > 0; }
};

/// @brief Which ground-truth layer is blended over the panorama.
enum class PanoOverlay { kNone, kDepth, kRegion };

/// @brief One episode at one step, as the panels see it.
struct EpisodeView {
  const engine::Trace* trace = nullptr;
  int step = 0;                              //!< index into trace->steps
  const sim::Building* building = nullptr;   //!< null when the building was not found
  Texture panorama;                          //!< rendered at the step's (viewpoint, heading); empty = graph-only
  Texture overlay;                           //!< the layer UiState::overlay asks for; may be empty
  const TopDownMap* map = nullptr;           //!< the current floor's map (one panel), or null
  Texture map_texture;
  const engine::Outcome* outcome = nullptr;  //!< the episode's final outcome, when known
  std::string label;                         //!< e.g. "branch 2" or "A: G,P,M"; may be empty
  /// @brief In-between frame of a video: the panorama is seen this far (0..1) along the hop to
  /// the chosen candidate, at the step's heading; 0 = at the step's viewpoint.
  double hop = 0.0;

  const engine::StepRecord& record() const { return trace->steps[static_cast<size_t>(step)]; }
  int steps() const { return static_cast<int>(trace->steps.size()); }
};

/// @brief The episode browser's input: a results directory's outcomes and metrics.
struct EpisodeList {
  std::vector<engine::Outcome> outcomes;
  engine::Metrics metrics;
  std::vector<std::string> first;  //!< instr_ids listed first (e.g. outcomes that flip in a diff)
  /// @brief Run B's outcome per instr_id when two runs are compared (empty: one run); the list
  /// then shows both outcomes and marks flips.
  std::map<std::string, engine::Outcome> compare;
  std::optional<engine::Metrics> metrics_b;  //!< run B's metrics when two runs are compared
  /// B − A in SR over the entries both hold, with its 95 % interval (engine/outcome_diff.h)
  std::optional<engine::PairedSrDifference> paired;
};

/// @brief Small UI state shared by the panels, plus the intents of the last frame.
struct UiState {
  // timeline
  int step = 0;
  bool playing = false;
  double play_steps_per_second = 2.0;
  double play_clock = 0.0;         //!< s accumulated towards the next step while playing
  // panorama
  PanoOverlay overlay = PanoOverlay::kNone;
  float overlay_alpha = 0.5f;
  // browser
  std::string tag_filter;          //!< "" = all episodes
  /// A stop-confusion cell clicked in the browser: only episodes with this (goal code, stop code;
  /// '-' = no region); (0, 0) = no such filter.
  std::pair<char, char> cell_filter{0, 0};
  bool confusion_large = false;    //!< the stop-location matrix shown large over the episode views
  int selected_episode = -1;       //!< index into EpisodeList::outcomes
  // config (live mode)
  bool cfg_g = true, cfg_g_oracle = false, cfg_p = true, cfg_p_oracle = false, cfg_m = true;
  int top_k = 3;
  int max_steps = 15;
  bool live = false;               //!< the front end holds an agent: stepping past the end runs it

  // intents, cleared by the front end after each frame
  std::optional<int> clicked_candidate;  //!< index into the step's candidates; -1 = STOP
  int clicked_view = 0;                  //!< which view (0 left, 1 right) the click was in
  std::optional<int> picked_episode;     //!< index into EpisodeList::outcomes
  bool step_live = false;                //!< "step" pressed at the last recorded step in live mode
  bool rerun = false;                    //!< "re-run" pressed in the config panel

  void clear_intents() {
    clicked_candidate.reset();
    clicked_view = 0;
    picked_episode.reset();
    step_live = false;
    rerun = false;
  }
  /// @brief The agent spec the config panel describes ("G,P*,M", "baseline" when empty).
  std::string spec() const;
};

}  // namespace toponav::ui
