#pragma once
/// @file
/// @brief Perception and localisation slots: room-type distributions of the current panorama and
/// of each candidate's view, and same-room scores of a new camera against earlier ones.
///
/// Two kinds of slot, told apart by their types (engine/ground_truth.h):
/// - `Perception` — a learned slot. It sees what the agent observed: the simulator's Observation
///   (the world-aligned panorama, candidate headings and distances, the pose) and the cameras the
///   agent placed earlier (their features and poses). Nothing of the building reaches it.
/// - `OraclePerception` — P* (one-hot ground truth, true room membership) and P~, the noisy
///   oracle: it observes a room type drawn from a documented confusion matrix (docs/engine.md) —
///   70 % correct for every class, errors mostly among similar types — and reports the posterior
///   of that observation; it is seeded per (episode seed, viewpoint), so a revisit sees the same
///   thing. Oracles read the answer through an OracleQuery, by name.
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "engine/ground_truth.h"
#include "sim/rng.h"
#include "sim/simulator.h"

namespace toponav::engine {

using ClassDistribution = std::vector<double>;  //!< size sim::kNumRegionCodes, sums to 1

/// @brief Score above which a new camera joins the best-scoring earlier camera's room (DESIGN.md).
inline constexpr double kSameRoomThreshold = 0.5;

/// @brief The confusion matrix of the noisy oracle: row = true code index, column = observed.
const std::vector<std::vector<double>>& noisy_confusion_matrix();
/// @brief One noisy-oracle observation of a room of true class index `truth`: a type drawn from
/// the matrix's row, reported as its posterior under a uniform prior (p(t | o) ∝ C[t][o]).
ClassDistribution noisy_posterior(int truth, sim::Rng& rng);
/// @brief Similarity groups the matrix confuses within ("lfnvr", "atS", ...).
const std::vector<std::string>& similarity_groups();

/// @brief What perception reports of one camera: its room-type distribution and the feature the
/// same-room classifier compares (empty for oracles).
struct CameraPercept {
  ClassDistribution probs;
  std::vector<float> feature;
  std::vector<float> appearance;  //!< colour numbers of the panorama (engine::panorama_appearance; empty for oracles)
};

/// @brief A camera as the same-room classifier sees it: the agent's own record of it.
struct CameraMemory {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  //!< m, from the observation's pose
  const std::vector<float>* feature = nullptr;          //!< CameraPercept::feature
  const std::vector<float>* appearance = nullptr;       //!< CameraPercept::appearance
};

/// @brief A room node as the join rule sees it: its cameras' scores against the new camera and
/// its fused room-type distribution.
struct RoomMemory {
  std::vector<double> camera_scores;            //!< same_room() of the new camera against each member
  const ClassDistribution* probs = nullptr;     //!< the room's fused distribution
};

/// @brief Default weight β of the views towards a viewpoint in its camera's distribution
/// (AgentConfig::view_evidence; docs/perception.md, "Views as evidence of the room they lead to"):
/// 0.75 on the shipped view model's views at softmax temperature 3 (about 0.25 on untempered
/// views, where it was chosen; the 1e-6 floor of ViewEvidence acts on the tempered view).
inline constexpr double kDefaultViewEvidence = 0.75;
/// @brief Largest β accepted from a user or a file (beyond it the views alone decide).
inline constexpr double kMaxViewEvidence = 10.0;

/// @brief Views towards a viewpoint seen so far, as evidence of its room type: Σ over the views
/// (one per place they were seen from) of log max(v_k, 1e-6), and how many were added.
struct ViewEvidence {
  ClassDistribution log_sum;
  int views = 0;
  void add(const ClassDistribution& view);
  /// @brief The views' normalised product Π v_k (empty when none was added): what they say alone.
  ClassDistribution distribution() const;
};

/// @brief A camera's distribution given the views towards it: p_k ∝ panorama_k · (Π views_k)^β,
/// renormalised; `panorama` unchanged when β = 0 or no view was seen.
ClassDistribution fuse_view_evidence(const ClassDistribution& panorama, const ViewEvidence& views, double beta);

/// @brief Bhattacharyya coefficient Σ √(p_k q_k) of two distributions: 1 when equal, 0 when disjoint.
double type_agreement(const ClassDistribution& p, const ClassDistribution& q);

/// @brief A learned perception slot: observations in, distributions out.
class Perception {
 public:
  virtual ~Perception() = default;
  /// @brief The camera at the observation's viewpoint (its world-aligned panorama).
  virtual CameraPercept perceive(const sim::Observation& o) const = 0;
  /// @brief Distribution over room types of what the panorama shows towards candidate `c`.
  virtual ClassDistribution view(const sim::Observation& o, const sim::Candidate& c) const = 0;
  /// @brief Scores in [0, 1] that camera `here` is in the same room as each of `earlier`.
  virtual std::vector<double> same_room(const CameraMemory& here, const std::vector<CameraMemory>& earlier) const = 0;
  /// @brief Scores in [0, 1] that the new camera (room-type distribution `here`) belongs to each
  /// room; the best above kSameRoomThreshold is joined. Default: the mean of the room's camera
  /// scores times the agreement of `here` with the room's fused type — one false pair score
  /// cannot merge a camera into a room of another type (docs/engine.md, Mapping).
  virtual std::vector<double> room_scores(const ClassDistribution& here, const std::vector<RoomMemory>& rooms) const;
  /// @brief Implementation name for traces and metrics.json.
  virtual std::string name() const = 0;
  /// @brief True when it needs panoramas (so it cannot run on graph-only buildings).
  virtual bool needs_pixels() const { return true; }
  /// @brief The world-aligned panorama's size it reads (width, height; the simulator renders
  /// Observation::world_panorama at it): the size its models were trained on.
  virtual std::pair<int, int> panorama_size() const = 0;
};

/// @brief Ground truth: what the view from viewpoint `from` towards its candidate `to` shows —
/// the labelled, included viewpoints in line of sight (`visible`) within ±30° of the candidate's
/// heading, each weighted by 1 / (1 + distance), `to` itself always included. Read only by the
/// oracles' views (OraclePerception::classify_view) and by the view model's training targets
/// (`train view --target cone`), never by a learned slot.
std::vector<std::pair<int, double>> view_cone(const sim::NavGraph& g, int from, int to);

/// @brief An oracle perception slot (P*, P~): reads the ground truth through the query.
class OraclePerception {
 public:
  virtual ~OraclePerception() = default;
  /// @brief Distribution over room types of the panorama at the query's viewpoint.
  virtual ClassDistribution classify(const OracleQuery& q) const = 0;
  /// @brief Distribution over room types of the view from the query's viewpoint towards `to`:
  /// the viewpoints in line of sight (`visible`) within ±30° of the candidate's heading, each
  /// weighted by 1 / (1 + distance), the candidate itself always included. So a view down a
  /// hallway shows the kitchen at its end.
  ClassDistribution classify_view(const OracleQuery& q, int to) const;
  /// @brief Scores in [0, 1] that the camera at the query's viewpoint is in the same room as the
  /// cameras at each of `others` (viewpoint indices).
  virtual std::vector<double> same_room(const OracleQuery& q, const std::vector<int>& others) const = 0;
  /// @brief Scores that the new camera belongs to each room: the room's best camera score —
  /// DESIGN's rule, which the oracles' per-decision scores are made for (docs/engine.md, Mapping).
  virtual std::vector<double> room_scores(const std::vector<RoomMemory>& rooms) const;
  /// @brief One viewpoint's room type as seen from `from` (-1: its own panorama).
  virtual ClassDistribution observe(const OracleQuery& q, int vp, int from) const = 0;
  virtual std::string name() const = 0;
};

std::unique_ptr<OraclePerception> make_ground_truth_perception();
std::unique_ptr<OraclePerception> make_noisy_oracle_perception();

/// @brief One-hot distribution of a code (uniform when the code is unknown).
ClassDistribution one_hot(char code);
/// @brief Code of the most probable class.
char argmax_code(const ClassDistribution& p);

}  // namespace toponav::engine
