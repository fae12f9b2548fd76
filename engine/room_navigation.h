#pragma once
/// @file
/// @brief The supplementary's Area-Goal task on room graphs (`experiment area-goal-rooms`,
/// `train navigator --level room`): the agent stands in a room, its actions are the rooms
/// adjacent to it and STOP (choosing the current room ends the episode); one step is one room
/// hop. docs/navigation.md gives the definitions:
///
/// - Episodes: every room paired with every room type present in the rooms reachable from it,
///   except its own type (the agent would already be there).
/// - Perception: perfect (the star rows: one-hot true types) or the noisy oracle's confusion
///   matrix (engine/perception.h noisy_posterior), drawn per (episode, room, where from), so a
///   room seen twice from the same place looks the same. The current room is seen from inside;
///   each adjacent room through the doorway from the current one.
/// - What the agent knows (its observed graph): the rooms it entered, with their inside
///   observations, and the edges it walked; the predictor (G) reads exactly that.
/// - Success: the final room (STOP or out of steps) has the goal type. SPL: S · ℓ / max(ℓ, p),
///   ℓ = hops from the start to the final room, p = hops taken (DESIGN's Area-Goal rule).
/// - Teacher: STOP in a goal-type room, else the adjacent room one hop closer to the nearest
///   goal-type room (lowest index among ties).
/// - M (map rule): unvisited adjacent rooms first; when every adjacent room is visited, only the
///   first hop towards the nearest entered room with an unvisited neighbour. STOP is never masked
///   by M; P masks it unless the goal is among the top-k classes (p > 0) of the current room.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "engine/navigator_features.h"
#include "engine/prediction.h"
#include "engine/predictor_data.h"
#include "models/navigator_net.h"

namespace toponav::engine {

struct RoomEpisode {
  int graph = 0;   //!< index into the graph list
  int start = 0;   //!< room index
  int goal = 0;    //!< class index (sim::kRegionCodes order)
};

/// @brief Every (start room, reachable type other than its own) of every graph, graph by graph,
/// rooms ascending, types ascending.
std::vector<RoomEpisode> room_episodes(const std::vector<PredictorGraph>& graphs);

/// @brief Hops from every room to the nearest room of class `goal` (-1: unreachable).
std::vector<int> hops_to_type(const PredictorGraph& g, int goal);

/// @brief The rule agent's type prior, counted on training graphs: prior[a][t] = mean over rooms
/// of type a (in graphs with a type-t room reachable from them) of 1 / (1 + hops to the
/// nearest type-t room); 0 where never counted.
using TypePrior = std::vector<std::vector<double>>;
TypePrior count_type_prior(const std::vector<PredictorGraph>& graphs);

/// @brief What the agent perceives and knows at one step.
struct RoomView {
  int goal = 0;
  int step = 0, max_steps = 15;
  ClassDistribution current;                      //!< the current room, seen from inside
  std::vector<ClassDistribution> candidates;      //!< adjacent rooms, seen from here
  std::vector<int> candidate_visits;              //!< times each was entered
  int current_visits = 0;
  const SceneGraph* known = nullptr;              //!< rooms entered (inside observations), walked edges
  int known_current = 0;                          //!< the current room's index in `known`
  std::vector<int> known_visits;                  //!< per known room
  const Prediction* prediction = nullptr;         //!< G's imagined rooms (empty without G)
  std::vector<float> previous;                    //!< previous_row() of the last action
};

/// @brief Scores the adjacent rooms, then STOP (last); the highest unmasked one is taken.
class RoomPolicy {
 public:
  virtual ~RoomPolicy() = default;
  virtual void begin(int goal) { (void)goal; }
  virtual std::vector<double> scores(const RoomView& v) = 0;
};

/// @brief The depth-first rule's scores: each adjacent room prior[its most likely type][goal]
/// (in [0, 1]), then STOP: 2 when the current room's most likely type is the goal, else −2.
std::vector<double> prior_room_scores(const TypePrior& prior, const RoomView& v);
/// @brief Uniform among the adjacent rooms and STOP (the random agent; it perceives nothing).
std::unique_ptr<RoomPolicy> make_random_room_policy(uint64_t seed);
/// @brief The depth-first rule agent: STOP when the current room's most likely type is the
/// goal, else adjacent rooms by prior[most likely type][goal] (with M this is depth first).
std::unique_ptr<RoomPolicy> make_prior_room_policy(std::shared_ptr<const TypePrior> prior);
/// @brief The learned navigator's logits (the rows of engine/navigator_features.h). With
/// `keep_tape` the logits keep their tape (training); `last_logits()` holds them. A residual net
/// corrects prior_room_scores() of `prior` (required then).
class LearnedRoomPolicy final : public RoomPolicy {
 public:
  LearnedRoomPolicy(const models::NavigatorNet& net, bool keep_tape, std::shared_ptr<const TypePrior> prior = nullptr)
      : net_(net), keep_(keep_tape), prior_(std::move(prior)) {}
  void begin(int goal) override;
  std::vector<double> scores(const RoomView& v) override;
  const std::vector<models::Var>& logits() const { return logits_; }

 private:
  const models::NavigatorNet& net_;
  bool keep_;
  std::shared_ptr<const TypePrior> prior_;
  models::LSTMState state_;
  std::vector<models::Var> logits_;
};

struct RoomRunConfig {
  int max_steps = 15;
  bool perfect = true;        //!< star: true types; else the noisy oracle
  bool map_rule = false;      //!< M
  bool stop_rule = false;     //!< P: STOP masked unless the goal is in the top-k of the current room's distribution
  int top_k = 3;
  const Predictor* predictor = nullptr;  //!< G; null without
  uint64_t seed = 0;          //!< the run's seed (noisy draws derive from it and the episode)
  /// student forcing: draw the action from the softmax of the unmasked scores with this RNG
  /// (training) instead of taking the best
  std::function<double()> sample;
  /// the first actions of the run (action indices as RoomRun::actions); each must be open
  std::vector<int> forced;
};

struct RoomRun {
  std::vector<int> rooms;           //!< start, then every room entered
  std::vector<int> teacher;         //!< per step: teacher's action index (STOP = candidates' count)
  /// per step: the teacher among the actions the rule layers leave open — STOP in a goal-type
  /// room, else the open adjacent room nearest (hops) to a goal-type room; what training imitates
  std::vector<int> open_teacher;
  std::vector<std::vector<bool>> masked;  //!< per step: masked actions (STOP last)
  std::vector<int> actions;         //!< per step: the action taken (same indexing)
  bool stopped = false;
  bool success = false;
  int hops = 0;
  int shortest = 0;                 //!< ℓ: hops from the start to the final room
  double spl = 0.0;                 //!< S · ℓ / max(ℓ, hops)
};

/// @brief Runs one episode. @throws toponav::Error on an episode the graph does not have
RoomRun run_room_episode(const PredictorGraph& g, const RoomEpisode& e, RoomPolicy& policy, const RoomRunConfig& c);

/// @brief SR and SPL (percent) of runs.
struct RoomScores {
  int episodes = 0;
  double sr = 0.0, spl = 0.0;
};
RoomScores score_room_runs(const std::vector<RoomRun>& runs);

struct RoomTraining {
  int epochs = 4;             //!< imitation epochs (0: none, then improve_epochs must be set)
  int batch = 16;             //!< episodes per Adam step
  float lr = 1e-3f;
  int episodes_per_epoch = 0; //!< 0 = all; else a random subset each epoch
  uint64_t seed = 0;
  /// set: a residual net (models::NavigatorConfig::residual) correcting prior_room_scores() of this prior
  std::shared_ptr<const TypePrior> residual_on;
  /// Rollout policy improvement after the imitation epochs (0: none). Each episode is run
  /// greedily; at every step each open action is tried and the run continued greedily from it
  /// (the same noisy draws), which gives that action's return R = success + SPL under the
  /// policy itself; the step's logits are trained (soft cross-entropy) towards softmax(R / τ) over
  /// the open actions, steps whose actions all return the same skipped. Unlike imitating the
  /// shortest-path teacher, which knows the graph, this scores each action by what the agent's
  /// own exploration makes of it within the step limit; averaged over training episodes, the
  /// target is the best action given what the agent sees.
  int improve_epochs = 0;
  float improve_lr = 1e-4f;
  float improve_temperature = 0.1f;
};

/// @brief The improvement phase's return of one run: success (0 or 1) + SPL (0..1).
double room_reward(const RoomRun& r);

/// @brief Student-forcing imitation on the training graphs' episodes: each episode is rolled
/// out with actions drawn from the current policy (rule layers of `run` applied), the loss is
/// the cross-entropy of every step's logits over the open actions against the open teacher
/// (RoomRun::open_teacher: without rule layers, the shortest-path teacher). `curve` receives the mean
/// loss of every epoch; `progress(epoch, loss)` after each. Then `opt.improve_epochs` of rollout
/// policy improvement (RoomTraining); `improve` receives each of its epochs' figures and
/// `progress(opt.epochs + k, greedy SR)` is called after epoch k.
struct RoomImproveLog {
  std::vector<float> greedy_sr;  //!< per epoch: SR (percent) of the greedy runs on the training episodes
  std::vector<float> best_sr;    //!< per epoch: share (percent) of episodes where the greedy run or one of its one-step deviations succeeds
};
models::NavigatorNet train_room_navigator(const std::vector<PredictorGraph>& graphs, bool graph_variant,
                                          const RoomRunConfig& run, const RoomTraining& opt,
                                          std::vector<float>* curve = nullptr,
                                          const std::function<void(int, float)>& progress = {},
                                          RoomImproveLog* improve = nullptr);

}  // namespace toponav::engine
