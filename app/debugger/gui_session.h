#pragma once
/// @file
/// @brief What the debugger window shows, and how it answers the user's intents — without GL or
/// GLFW (app/debugger/window.h draws it). Three ways in: a recorded trace (replay), an eval results
/// directory (browser; two to compare), or live mode (an agent stepped by hand). Clicking a
/// candidate of a replay or a results episode turns it into a live session whose first branch is
/// the recording, so overrides show beside what they forked from.
#include <memory>
#include <string>
#include <vector>

#include "app/debugger/live_session.h"
#include "app/debugger/results_session.h"
#include "engine/episode.h"
#include "engine/trace.h"
#include "sim/building.h"
#include "ui/debugger_frame.h"

namespace toponav::app {

/// @brief The traces one frame shows (one, or two side by side).
struct ShownTraces {
  int count = 1;
  const engine::Trace* traces[2] = {nullptr, nullptr};
  const engine::Outcome* outcomes[2] = {nullptr, nullptr};
  std::string labels[2];
  std::shared_ptr<const sim::Building> building;
  /// Changes whenever other traces are shown (their images must be rebuilt then).
  std::string key;
};

class GuiSession {
 public:
  /// @brief Replay of one trace. @throws sim::Error on an empty trace or a missing building
  /// `textures` (every factory): where the buildings' furniture textures resolve.
  static GuiSession replay(engine::Trace trace, const std::string& buildings_override,
                           std::shared_ptr<sim::TextureStore> textures);
  /// @brief Results browser of `dirs` (one run, or A and B). @throws sim::Error on no episodes
  static GuiSession results(const std::vector<std::string>& dirs, const std::string& buildings_override,
                            std::shared_ptr<sim::TextureStore> textures);
  /// @brief Live mode on the first episode of `episodes_file`: agent `G,P,M`, 15 steps, top-3,
  /// stepped once. @throws sim::Error on a bad episodes file or building
  static GuiSession live(const std::string& buildings, const std::string& episodes_file,
                         std::shared_ptr<sim::TextureStore> textures);

  /// @brief The traces to draw this frame.
  ShownTraces shown();
  /// @brief Whether the session is live (the ui shows the step and override controls then).
  bool is_live() const { return live_ != nullptr; }
  /// @brief The results list for the episode browser, or null.
  const ui::EpisodeList* list() const { return results_ ? &results_->list() : nullptr; }
  /// @brief Carries out the intents `ui` holds after a frame (pick an episode, override a step,
  /// step or re-run live); errors are printed, not thrown, so the window stays open.
  void carry_out(ui::UiState& ui);

 private:
  GuiSession() = default;
  std::unique_ptr<ResultsSession> results_;
  std::unique_ptr<LiveSession> live_;
  std::shared_ptr<const sim::Building> building_;
  engine::Trace replay_;
  engine::Episode live_episode_;
  int current_branch_ = 0;
  int shown_branch_[2] = {0, 0};   //!< live branch index of each view (set by shown())
  int live_generation_ = 0;        //!< bumped when a replay turns into a live session
  const engine::Outcome* replay_outcome_ = nullptr;
};

}  // namespace toponav::app
