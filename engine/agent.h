#pragma once
/// @file
/// @brief The agent: each step = observe → perceive → map → predict → navigate → act, returning
/// a StepRecord. Copyable (copies share the immutable building, models and renderer), so a
/// debugger can branch it; `step` takes an optional forced action (a user's override).
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "engine/agent_spec.h"
#include "engine/episode.h"
#include "engine/geodesic.h"
#include "engine/ground_truth.h"
#include "engine/learned_navigator.h"
#include "engine/navigator.h"
#include "engine/perception.h"
#include "engine/prediction.h"
#include "engine/step_record.h"
#include "sim/simulator.h"

namespace toponav::engine {

/// @brief The slot implementations an agent spec resolves to (shared, immutable). A slot holds a
/// learned implementation (it sees observations only) or an oracle (it also reads the ground
/// truth): never both.
struct AgentModules {
  std::shared_ptr<const Perception> perception;               //!< learned P
  std::shared_ptr<const OraclePerception> perception_oracle;  //!< P*, P~ (and the random agent's)
  std::shared_ptr<const Predictor> predictor;                 //!< G (the CGGN, or the type-Markov stand-in); null without G
  std::shared_ptr<const OraclePredictor> predictor_oracle;    //!< G*
  /// the learned navigator (engine/learned_navigator.h); empty = the heuristic navigator
  LearnedNavigator navigator;
  /// @brief Resolves a spec: P* → ground truth, P~ → the noisy oracle, otherwise `learned` (the
  /// learned perception, engine/learned_perception.h; required then); G* → oracle, G →
  /// `predictor` (required then: the CGGN, engine/learned_prediction.h, or the type-Markov
  /// stand-in), no G → none.
  /// @throws sim::Error("--agent", ...) when a required implementation is missing
  static AgentModules resolve(const AgentSpec& spec, std::shared_ptr<const Predictor> predictor,
                              std::shared_ptr<const Perception> learned = nullptr);
  /// @brief Implementation per slot, for metrics.json and traces.
  std::map<std::string, std::string> slot_names(const AgentSpec& spec) const;
  std::string perception_name() const { return perception ? perception->name() : perception_oracle->name(); }
  bool has_predictor() const { return predictor || predictor_oracle; }
  std::string predictor_name() const {
    return predictor ? predictor->name() : predictor_oracle ? predictor_oracle->name() : "none";
  }
};

struct AgentConfig {
  AgentSpec spec;
  int max_steps = 15;
  int top_k = 3;
  /// β of the views towards a viewpoint in its new camera's distribution (fuse_view_evidence),
  /// learned perception only; 0 = the classifier's panorama alone (traces and runs before it).
  double view_evidence = kDefaultViewEvidence;
  uint64_t seed = 0;            //!< the run's --seed; the episode's seed derives from it and instr_id
  NavigatorWeights weights;
  bool render = false;          //!< panoramas in observations (live debugging); eval leaves it off
  int pano_width = 512, pano_height = 256;
};

/// @brief Success viewpoints of an episode: goal-type viewpoints (room goals), or viewpoints
/// within 3 m of one that sees the target (object goals).
std::vector<int> success_viewpoints(const sim::Building& b, const Episode& e,
                                    const std::vector<std::vector<int>>& visible_objects);

/// @brief Checks what an agent will need of episode `e` on building `b` before any agent runs (an
/// eval validates every episode first, so a bad entry fails in a second, not after the run):
/// a known start viewpoint, a finite heading, a goal room type or a target object the
/// building has, and at least one success viewpoint.
/// @throws sim::Error("episode <path_id>", problem)
void check_episode(const sim::Building& b, const Episode& e, const std::vector<std::vector<int>>& visible_objects);

/// @brief The simulator settings an agent of `spec` needs when episodes run unwatched (eval,
/// batch jobs): no display panorama; the world-aligned panorama when the perception is learned,
/// rendered single-threaded (episodes already run one per core).
sim::SimulatorConfig agent_simulator_config(const AgentSpec& spec, const AgentModules& modules);

class Agent {
 public:
  /// @throws sim::Error when the spec needs pixels on a graph-only building, the start is
  /// unknown, the goal is unknown or absent from the building, or `truth` is not of `world`'s
  /// building.
  /// @param world a simulator of the episode's building (copied; copies share its tables, so
  /// one per building serves every episode on it)
  /// @param truth the building's ground truth (GroundTruth::of(world)), read only by the oracle
  /// slots, the teacher and the records' truth fields
  Agent(const sim::Simulator& world, std::shared_ptr<const GroundTruth> truth, const Episode& episode,
        size_t instruction, AgentConfig config, AgentModules modules);

  /// @brief Student forcing (training the learned navigator): each step's action is drawn from
  /// the navigator's probabilities with `uniform()` ∈ [0, 1) instead of taking the best.
  void set_student_forcing(std::function<double()> uniform) { sample_ = std::move(uniform); }
  /// @brief The learned navigator's logits of the last step (with their tape), or null.
  const models::Var& navigator_logits() const { return nav_.logits; }
  /// @brief The viewpoint's geodesic distance to the nearest success viewpoint (the teacher's).
  double distance_to_goal(int viewpoint) const { return to_goal_->distance[static_cast<size_t>(viewpoint)]; }

  /// @brief One step. `forced`: a viewpoint id among the candidates, or "" for STOP.
  /// @throws sim::Error when done or when `forced` names no candidate
  StepRecord step(const std::optional<std::string>& forced = std::nullopt);

  bool done() const { return done_; }
  bool stopped() const { return stopped_; }
  int steps() const { return steps_; }
  const std::vector<int>& trajectory() const { return trajectory_; }
  const std::vector<double>& headings() const { return headings_; }
  /// @brief The trajectory as viewpoint ids, start first.
  std::vector<std::string> trajectory_ids() const;
  std::optional<int> grounded_object() const { return grounded_; }
  const std::string& instr_id() const { return instr_id_; }
  const SceneGraph& graph() const { return graph_; }
  const sim::Observation& observation() const { return sim_.current(); }
  const AgentConfig& config() const { return config_; }
  const AgentModules& modules() const { return modules_; }
  char goal() const { return goal_; }

 private:
  /// The phases of a step (step() runs them in order).
  void perceive_and_map(const sim::Observation& obs, StepRecord& rec);
  void view_candidates(const sim::Observation& obs, StepRecord& rec);
  void predict(StepRecord& rec) const;
  int choose(StepRecord& rec, bool goal_object_visible, const std::optional<std::string>& forced);
  void record_truth(StepRecord& rec) const;
  void act(StepRecord& rec);
  OracleQuery oracle_query() const;

  std::shared_ptr<const GroundTruth> truth_;
  AgentConfig config_;
  AgentModules modules_;
  sim::Simulator sim_;
  std::string instr_id_;
  uint64_t episode_seed_ = 0;
  char goal_ = 0;
  std::optional<int> goal_object_;
  std::string goal_object_class_;
  std::shared_ptr<const DistanceField> to_goal_;  //!< towards the nearest success viewpoint
  SceneGraph graph_;
  std::map<int, ViewEvidence> views_towards_;  //!< per viewpoint index: the views towards it seen so far
  std::set<std::pair<int, int>> views_seen_;    //!< (from, to) already in views_towards_: one view per place
  std::vector<std::vector<float>> camera_features_;  //!< per camera node: CameraPercept::feature
  std::vector<std::vector<float>> camera_appearance_;  //!< per camera node: CameraPercept::appearance
  KnownMap map_;
  int prev_camera_ = -1;
  int steps_ = 0;
  bool done_ = false, stopped_ = false;
  std::optional<int> grounded_;
  void ground(const std::vector<ObjectRecord>& objects);
  std::vector<int> trajectory_;
  std::vector<double> headings_;
  uint64_t random_state_ = 0;  //!< the random agent's draws, advanced per step
  LearnedNavigatorState nav_;
  std::function<double()> sample_;
};

}  // namespace toponav::engine
