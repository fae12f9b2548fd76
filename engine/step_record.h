#pragma once
/// @file
/// @brief One step of an episode as one plain record: everything a panel shows, and the ground
/// truth a debugger needs. Produced by Agent::step, stored in traces, drawn by ui/.
#include <optional>
#include <string>
#include <vector>

#include "engine/prediction.h"
#include "engine/scene_graph.h"

namespace toponav::engine {

/// @brief A navigable candidate and how the navigator judged it.
struct CandidateRecord {
  std::string viewpoint;
  int index = -1;                 //!< NavGraph index
  double heading = 0.0;           //!< absolute, radians
  double rel_heading = 0.0;       //!< relative to the agent, radians
  double elevation = 0.0;         //!< radians
  double distance = 0.0;          //!< m
  ClassDistribution view;         //!< perception of the view towards it
  bool visited = false;
  double progress = 0.0;          //!< map-progress term of the score
  double logit = 0.0;             //!< the navigator's score
  double prob = 0.0;              //!< softmax over unmasked actions
  bool masked = false;
  std::string mask_rule;          //!< which rule masked it ("M: visited", "M: backtrack", ...)
  /// The logit's terms, in order, summing to it ("goal in view", "subgoal in view", "frontier",
  /// "progress" for the heuristic; "network", or "heuristic" + "correction" for the residual net).
  std::vector<std::pair<std::string, double>> terms;
};

/// @brief What the agent saw of an object (a grounding candidate).
struct ObjectRecord {
  int id = -1;
  std::string cls;
  double heading = 0.0;
  double distance = 0.0;
};

/// @brief Ground truth at the step's viewpoint (for debugging; never used by non-oracle slots).
struct StepTruth {
  int region = -1;
  char type = 0;
  double distance_to_goal = 0.0;  //!< m, geodesic to the nearest success viewpoint
  int next_region = -1;           //!< true next region on the shortest path (-1 at the goal)
};

struct StepRecord {
  int step = 0;                   //!< 0-based decision index
  std::string viewpoint;
  int viewpoint_index = -1;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  //!< m
  double heading = 0.0;           //!< radians; the panorama is rendered at (viewpoint, heading)
  double elevation = 0.0;

  // perception & mapping
  ClassDistribution perception;   //!< the camera's room-type distribution (the panorama's, with view_evidence fused in)
  /// New camera, learned perception: the normalised product of the views towards this viewpoint
  /// seen from earlier places (fused into `perception` with AgentConfig::view_evidence); empty when none.
  ClassDistribution view_evidence;
  bool new_camera = false;        //!< this step added a camera node (first visit)
  std::vector<std::pair<int, double>> same_room;  //!< (camera id, score) against earlier cameras
  std::vector<std::pair<int, double>> room_scores;  //!< (room id, score) the join rule compared (docs/engine.md)
  int camera = -1;                //!< camera node of this viewpoint
  int room = -1;                  //!< room node the camera is in
  SceneGraph graph;               //!< after mapping
  // prediction
  Prediction prediction;
  // navigation
  std::vector<CandidateRecord> candidates;
  double stop_logit = 0.0, stop_prob = 0.0;
  std::vector<std::pair<std::string, double>> stop_terms;  //!< STOP's logit split as the candidates' are
  bool stop_masked = false;
  std::string stop_mask_rule;
  int chosen = -1;                //!< index into candidates; -1 = STOP
  bool forced = false;            //!< the user's override
  std::string teacher;            //!< the teacher's viewpoint ("" = STOP)
  std::vector<ObjectRecord> objects;  //!< visible objects
  std::optional<int> grounded_object;  //!< object goals: at STOP, or on the last step when out of steps
  StepTruth truth;

  bool stopped() const { return chosen < 0; }
  /// @brief The viewpoint moved to ("" when STOP).
  std::string chosen_viewpoint() const { return chosen < 0 ? "" : candidates[chosen].viewpoint; }
};

}  // namespace toponav::engine
