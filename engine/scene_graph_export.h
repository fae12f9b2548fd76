#pragma once
/// @file
/// @brief One step's scene graph, imagined rooms included, as JSON or as Graphviz DOT
/// (`toponav export`; docs/debugger.md, "Export"). Pure functions of a loaded trace.
///
/// Both carry the three levels (building → rooms → cameras), the traversability edges, the
/// imagined rooms of the prediction with their class distributions, and every imagined edge with
/// its probability over [current room, imagined 0, imagined 1, …]. Where the trace knows it, a
/// camera carries its true region (`true_region`, the region the agent stood in when it added
/// the camera: ground truth recorded for debugging, never seen by the agent) and a room the
/// true regions of its cameras.
#include <string>

#include "engine/trace.h"

namespace toponav::engine {

/// @brief JSON text (indented, sorted keys) of step `step` of `t`.
/// @throws std::out_of_range naming the valid steps when `step` is not one
std::string scene_graph_json(const Trace& t, int step);
/// @brief DOT text (`graph scene { … }`) of step `step`: rooms as boxes holding their top classes,
/// cameras as small ellipses joined to their room by dotted composition edges, walked edges solid,
/// imagined rooms dashed with their top-3 classes, imagined edges dashed with their probability
/// (those below 0.05 left out).
std::string scene_graph_dot(const Trace& t, int step);

}  // namespace toponav::engine
