#pragma once
/// @file
/// @brief How well the view model names where candidates lead (eval-perception's view_top1) and
/// the panorama sets it is trained and scored on (app/cmd_view.cpp).
#include <filesystem>
#include <string>
#include <vector>

#include "engine/room_classifier_data.h"
#include "engine/view_data.h"
#include "models/room_classifier.h"
#include "models/view_net.h"

namespace toponav::app {

struct ViewScores {
  int candidates = 0;             //!< views scored (candidates whose room type is a class)
  double top1 = 0.0;              //!< % whose top class is the candidate's room type
  int other_room_candidates = 0;  //!< of them, candidates in another region than the camera
  double top1_other_room = 0.0;   //!< % right among those
};

ViewScores score_views(const models::ViewNet& net, const engine::ViewSamples& s);

/// @brief The labelled panoramas of `dirs` at `cnn`'s input size, rendered (or from `cache`).
engine::PanoramaSet panorama_set_for(const models::RoomClassifier& cnn, const std::vector<std::filesystem::path>& dirs,
                                     const std::string& cache, int threads, bool quiet, const char* what);

}  // namespace toponav::app
