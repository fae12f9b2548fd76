#pragma once
/// @file
/// @brief One function per subcommand. main.cpp parses flags (CLI11 lives only there) and calls
/// these; they throw sim::Error (or std::exception) with a one-line reason on bad input.
#include <optional>
#include <string>
#include <vector>

namespace toponav::app {

struct GenArgs {
  std::string split = "train";  //!< train | val | test
  int count = 0;                //!< 0 = the default count of the split (61 / 11 / 18)
  uint64_t seed = 0;
  std::string out;
  bool force = false;  //!< write --out even when it holds files toponav did not write (they may be lost)
  bool quiet = false;
};
int cmd_gen(const GenArgs& a);

struct ImportMp3dArgs {
  std::string connectivity;  //!< folder of <scan>_connectivity.json
  std::string labels;        //!< vp2room_label.json
  std::string scans;         //!< optional: file with one scan id per line
  std::string out;
  bool force = false;  //!< write --out even when it holds files toponav did not write (they may be lost)
};
int cmd_import_mp3d(const ImportMp3dArgs& a);

struct ImportMeshArgs {
  std::string mesh;     //!< any assimp-readable mesh
  std::string regions;  //!< REGIONS.json (DESIGN.md Conventions)
  std::string out;      //!< the building directory to write
  bool force = false;  //!< write --out even when it holds files toponav did not write (they may be lost)
};
int cmd_import_mesh(const ImportMeshArgs& a);

struct FurnitureCacheArgs {
  std::string catalogue;  //!< folder of .sh3f files; "" = TOPONAV_FURNITURE_CATALOGUE or Debian's
  std::string out;        //!< cache root; "" = TOPONAV_FURNITURE_CACHE or ~/.cache/toponav/furniture
  bool force = false;     //!< rebuild even when the cache exists, and write into a --out holding other files
};
int cmd_furniture_cache(const FurnitureCacheArgs& a);

struct InfoArgs {
  std::string building;
  bool json = false;
  bool viewpoints = false;  //!< also list every viewpoint (id, region, type, floor, position)
};
int cmd_info(const InfoArgs& a);

struct PanoArgs {
  std::string building;
  std::string viewpoint;
  double heading_deg = 0.0;
  double elevation_deg = 0.0;
  std::string size = "512x256";
  std::string kind = "rgb";  //!< rgb | depth | region | object
  std::string out;
};
int cmd_pano(const PanoArgs& a);

struct MapArgs {
  std::string building;
  std::string out;
  std::optional<int> floor;  //!< none = all floors side by side
  std::string trace;  //!< draw this trace's path, shortest path and goal rooms
};
int cmd_map(const MapArgs& a);

struct StatsArgs {
  std::string buildings;
  std::string reference;       //!< MP3D dir (connectivity/ + vp2room_label.trainval.json + scenes_train.txt)
  std::string save_reference;  //!< write the reference statistics to this JSON file
  std::string json_out;        //!< optional machine-readable output
  bool verbose = false;        //!< a line per building read (stderr)
};
int cmd_stats(const StatsArgs& a);

struct EvalColourArgs {
  std::string train, test;  //!< folders of building folders
  std::string size = "128x64";
  std::string out;          //!< optional JSON with per-class figures
  bool quiet = false;
};
int cmd_eval_colour(const EvalColourArgs& a);

struct DemoArgs {
  std::string out = "out";  //!< the README's layout: out/buildings/, out/episodes/, out/demo/<id>/
  bool force = false;  //!< write --out even when it holds files toponav did not write (they may be lost)
};
int cmd_demo(const DemoArgs& a);

struct EpisodesArgs {
  std::string buildings;       //!< folder of building folders
  std::string task = "area";   //!< area | object
  int count = 100;
  uint64_t seed = 0;
  std::string out;
  std::string evaluate_parser;  //!< REVERIE file: print the parser's goal-room accuracy and exit
  std::string labels;           //!< vp2room_label.json with the true goal rooms for evaluate_parser
};
int cmd_episodes(const EpisodesArgs& a);

struct EvalArgs {
  std::string buildings;
  std::string episodes;
  std::string agent = "G,P,M";
  std::string predictor;       //!< G's weights ("" = resources/models/predictor.tnw; "markov" = the stand-in)
  std::string navigator = "heuristic";  //!< a navigator weight file, or "heuristic"
  int max_steps = 15;
  int top_k = 3;
  double view_evidence = 0.75;  //!< AgentConfig::view_evidence: engine::kDefaultViewEvidence (a test holds them equal)
  uint64_t seed = 0;
  int threads = 0;             //!< 0 = hardware concurrency (at most 2 on these machines)
  std::string out;
  bool force = false;  //!< write --out even when it holds files toponav did not write (they may be lost)
  bool quiet = false;
  std::string shard;   //!< "I/N": only the I-th of N blocks of the entries ("" = all)
  bool resume = false; //!< --out holds this run, stopped: run the entries it lacks
  int cache_mb = 256;  //!< bound of the learned perception's memo of network outputs
};
int cmd_eval(const EvalArgs& a);

/// @brief `merge`: the shards of one eval run → exactly the folder the whole run writes.
struct MergeArgs {
  std::vector<std::string> shards;
  std::string out;
  bool force = false;
};
int cmd_merge(const MergeArgs& a);

struct DiffArgs {
  std::string a, b;
  bool other_episodes = false;  //!< pair by instr_id although the runs read different episodes files
};
int cmd_diff(const DiffArgs& a);

/// @brief `experiment ablation`: the paper's ablation rows on one episode set (app/cmd_experiment.cpp).
struct ExperimentArgs {
  std::string what;            //!< ablation | area-goal-rooms
  std::string buildings;       //!< ablation
  std::string episodes;        //!< ablation
  std::string train, eval;     //!< area-goal-rooms: folders of building folders (either kind)
  int max_steps = 15;          //!< area-goal-rooms: room steps
  int epochs = 4;              //!< area-goal-rooms: navigator epochs (student forcing)
  int predictor_iterations = 2000;  //!< area-goal-rooms: CGGN training steps when --predictor is not given
  bool map_rule = false;       //!< area-goal-rooms: the learned rows also apply M
  bool residual = false;       //!< area-goal-rooms: the learned rows correct rule_dfs_prior's scores
  int improve = 0;             //!< area-goal-rooms: rollout-improvement epochs after the imitation (engine::RoomTraining)
  float improve_lr = 1e-4f;    //!< area-goal-rooms: their Adam learning rate
  float improve_temperature = 0.1f;  //!< area-goal-rooms: τ of their targets softmax(return / τ)
  int train_episodes = 0;      //!< area-goal-rooms: training episodes per epoch (0 = all; else a random subset)
  std::vector<std::string> rows;  //!< area-goal-rooms: a subset of the rows, in table order of the user's list (empty = all)
  std::string navigator = "heuristic";  //!< ablation: as eval's --navigator
  std::string predictor;       //!< as eval's --predictor
  uint64_t seed = 0;
  int threads = 0;
  std::string out;
  bool force = false;
  bool quiet = false;
};
int cmd_experiment(const ExperimentArgs& a);
/// @brief The rows of `experiment ablation`, in table order ("@50" = 50 steps, else 15).
const std::vector<std::string>& ablation_rows();
/// @brief `experiment area-goal-rooms` (app/cmd_area_goal_rooms.cpp).
int experiment_area_goal_rooms(const ExperimentArgs& a);
/// @brief Its rows, in table order.
const std::vector<std::string>& area_goal_room_rows();

/// @brief `parse "INSTRUCTION"`: the parsed goal as JSON (app/cmd_parse.cpp).
struct ParseArgs {
  std::string instruction;
};
int cmd_parse(const ParseArgs& a);

/// @brief `train perception` options beyond DESIGN's (docs/perception.md).
struct TrainPerceptionArgs {
  int epochs = 14;
  bool epochs_given = false;            //!< --epochs was given (train view keeps its own default otherwise)
  std::string size = "128x64";          //!< classifier input WIDTHxHEIGHT (divides render_size)
  std::string render_size = "512x256";  //!< panoramas rendered at, then box-filtered to `size`; stored in the weights
  std::string loss = "focal";           //!< focal (gamma 0.5) | ce
  float gamma = 0.5f;
  std::string width = "16,32,64,128";   //!< channels per conv stage
  int stem_stride = 1;                  //!< stride of the first conv
  int batch = 32;
  float lr = 2e-3f;
  float class_weight_power = 0.5f;      //!< class weight ∝ (mean count / count)^power
  std::string classes;                  //!< region codes kept; "" = models::kDefaultRoomClasses
  std::string curve;                    //!< loss-curve PNG; "" = WEIGHTS with .loss.png
  std::string eval_buildings;           //!< optional: score on these after training
  std::string report;                   //!< optional: JSON with settings, times, scores
  std::string cache;                    //!< optional: folder caching rendered panorama sets
  int threads = 2;
  bool quiet = false;
};

/// @brief `train predictor` options (the CGGN, app/cmd_predictor.cpp).
struct TrainPredictorArgs {
  std::string val;          //!< validation buildings (a validation loss on the curve)
  int iterations = 0;       //!< 0 = the default of engine::PredictorTraining
  int hidden = 0, layers = 0, mixtures = 0, nodes = 0;  //!< 0 = models::CggnConfig's
  double soft_share = -1;   //!< < 0 = the default
  double shortest_share = -1;  //!< < 0 = the default
  double nearest_share = -1;   //!< < 0 = the default
  double lr_final = 1.0;       //!< final step size as a share of the first (cosine); 1 = constant
  double weight_decay = 0.0;   //!< decoupled weight decay (AdamW); 0 = plain Adam
  std::string init;            //!< "" = a random net; else the weights training starts from
};

struct TrainNavigatorArgs {
  std::string agent = "G";        //!< SPEC of the variant
  std::string level = "viewpoint";  //!< viewpoint | room
  std::string predictor;          //!< G's weights ("" = the shipped CGGN)
  int max_steps = 15;
  int count = 1000;               //!< viewpoint level: training episodes generated on the buildings
  bool residual = false;          //!< the net corrects a rule: the heuristic (viewpoint level), rule_dfs_prior (room level)
};

struct TrainArgs {
  std::string what;            //!< markov | perception | localizer | view | predictor | navigator
  std::string buildings;
  std::string out;
  uint64_t seed = 0;
  TrainPerceptionArgs perception;
  std::string pose = "fourier";  //!< localizer: none | raw | fourier
  std::string appearance = "on";  //!< localizer: on | off (compare the cameras' colours)
  std::string classifier;        //!< localizer, view: room classifier weights ("" = the shipped one)
  std::string calibrate;         //!< view: held-out buildings the softmax temperature is fit on ("" = none)
  double view_temperature = 0.0;  //!< view: the softmax temperature to store (0 = none; the shipped file: 3)
  bool variants = false;         //!< localizer: also train the other two pose variants (<out stem>.<pose>.tnw)
  bool view_fine = false;        //!< view: rows also pool the classifier's map of the stage before the last
  std::string view_target = "own";  //!< view: own (the candidate's room type) | cone (the types its view cone shows)
  TrainPredictorArgs predictor;
  TrainNavigatorArgs navigator;
};
int cmd_train(const TrainArgs& a);
int cmd_train_perception(const TrainArgs& a);
/// @brief `train localizer`: the same-room MLP (app/cmd_localizer.cpp).
int cmd_train_localizer(const TrainArgs& a);
/// @brief `train view`: the view model (app/cmd_view.cpp).
int cmd_train_view(const TrainArgs& a);

/// @brief `train predictor` (app/cmd_predictor.cpp).
int cmd_train_predictor(const TrainArgs& a);
/// @brief `train navigator` (app/cmd_navigator.cpp).
int cmd_train_navigator(const TrainArgs& a);

struct EvalPredictorArgs {
  std::string buildings;
  std::string weights;   //!< "" = resources/models/predictor.tnw
  std::string markov;    //!< type-Markov table ("" = resources/type_markov.json)
  int nodes = 5;         //!< B; the weights must generate this many
  int samples = 3000;
  uint64_t seed = 0;
  int threads = 0;
  std::string out;
};
int cmd_eval_predictor(const EvalPredictorArgs& a);

struct EvalLocalizerArgs {
  std::string buildings;             //!< test buildings
  std::vector<std::string> weights;  //!< same-room weight files (empty = the shipped one)
  std::string classifier;            //!< "" = the shipped room classifier
  uint64_t seed = 0;                 //!< pair sampling
  std::string cache;                 //!< panorama-set cache folder
  std::string out;                   //!< metrics JSON
  std::string append_md;             //!< optional: append a results table to this markdown file
  std::string command_line;          //!< for the table's provenance line
};
int cmd_eval_localizer(const EvalLocalizerArgs& a);

struct EvalMappingArgs {
  std::vector<std::string> results;  //!< eval results directories (one table row each)
  std::string buildings;             //!< replaces the traces' buildings root
  std::string out;                   //!< metrics JSON
  std::string append_md;             //!< optional markdown file to append the table to
  std::string command_line;
};
int cmd_eval_mapping(const EvalMappingArgs& a);

struct EvalPerceptionArgs {
  std::string buildings;
  std::string weights;   //!< folder with room_classifier.tnw, or the file; "" = resources/models
  std::string out;       //!< metrics.json; pictures beside it (<stem>.per_class.png, <stem>.confusion.png)
  std::string cache;     //!< optional: folder caching rendered panorama sets
  int threads = 2;
  bool quiet = false;
};
int cmd_eval_perception(const EvalPerceptionArgs& a);

struct PlotArgs {
  std::vector<std::string> results;  //!< one or two results directories
  std::string buildings;             //!< replaces the traces' buildings root (for the floors charts)
  std::string out;
  bool force = false;
};
int cmd_plot(const PlotArgs& a);

struct ExportArgs {
  std::string trace;
  int step = 0;
  std::string format = "json";  //!< json | dot
  std::string out;              //!< "" = stdout
};
int cmd_export(const ExportArgs& a);

struct RenderArgs {
  std::string trace;        //!< one trace file
  std::vector<std::string> results;  //!< or an eval results directory (one video per matching episode); two with --episode: side by side
  std::string episode;      //!< with --results: this episode's frames (instr_id); with two runs, both side by side
  std::string override_at;  //!< with --trace: "K:VIEWPOINT" or "K:STOP" — the counterfactual branch beside the recording
  std::string filter;       //!< with --results: a failure tag (wrong_room_stop, loop, timeout, ...)
  std::string buildings;    //!< replaces the trace's buildings root
  int step = -1;            //!< render only this step (a bug report's frame)
  std::string out;          //!< frames folder (--trace) or videos folder (--results)
  std::string video;        //!< --trace: also write this MP4
  int tween = 1;            //!< video frames per step: 1 + in-between frames along each hop
  std::string shard;        //!< with --results: "I/N", only the I-th (from 0) of N blocks of the episodes picked
  bool force = false;  //!< write --out even when it holds files toponav did not write (they may be lost)
};
int cmd_render(const RenderArgs& a);

struct GuiArgs {
  std::string buildings, episodes, trace;
  std::vector<std::string> results;  //!< one results directory, or two: A and B side by side (flips first)
  std::string screenshot;  //!< debug/tests: write the window's frame here after `frames` frames, then exit
  int frames = 3;
};
int cmd_gui(const GuiArgs& a);

int cmd_bench(int argc, char** argv);

}  // namespace toponav::app
