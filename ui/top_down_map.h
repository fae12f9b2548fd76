#pragma once
/// @file
/// @brief Top-down map of a building drawn with OpenCV: per floor a panel with regions coloured
/// by type, viewpoints, navigable edges, plus a legend and a scale bar.
#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <vector>

#include "sim/building.h"

namespace toponav::ui {

/// @brief Which floor each viewpoint is on, bottom floor first.
///
/// With Building::floors the levels are those floors; without (graph-only buildings) they are
/// clusters of non-stairs viewpoints by floor height z − camera height, a new floor starting
/// where sorted heights jump by more than kFloorGap. Every viewpoint, stairs ones included, then
/// goes to the level whose height is nearest.
struct FloorLevels {
  static constexpr double kFloorGap = 1.8;  //!< m
  std::vector<int> ids;              //!< floor index per level (Floor::index; 0.. for clusters)
  std::vector<double> z;             //!< m, floor surface height per level
  std::vector<int> viewpoint_level;  //!< per viewpoint of building.nav: position in ids / z
};

/// @brief Computes the floor levels of a building (see FloorLevels).
FloorLevels floor_levels(const sim::Building& building);

/// @brief Drawing options.
struct TopDownMapConfig {
  int floor = -1;                 //!< floor index (FloorLevels::ids) to draw; -1 = all, side by side
  std::vector<int> floors;        //!< these floors only, side by side, bottom first (overrides `floor` when set)
  double pixels_per_metre = 0.0;  //!< px/m; 0 = fit the largest floor into max_panel_px
  int max_panel_px = 640;         //!< px, longer side of the largest floor when auto-scaling
  bool labels = true;             //!< write region code and name inside each region
  bool legend = true;             //!< legend column on the right
};

/// @brief Where one floor's world xy lands in the map image (for overlays such as paths).
struct MapPanel {
  int floor = 0;                //!< floor index (FloorLevels::ids)
  double z = 0.0;               //!< m, floor surface height
  cv::Rect rect;                //!< px, the panel's drawing area in the image
  Eigen::Vector2d world_min = Eigen::Vector2d::Zero();  //!< m, xy shown at the bottom-left
  Eigen::Vector2d world_max = Eigen::Vector2d::Zero();  //!< m, xy shown at the top-right
  double pixels_per_metre = 1.0;
  std::vector<int> viewpoints;  //!< indices into building.nav.viewpoints on this floor

  /// @brief Image position of a world point (+x right, +y up in the image).
  cv::Point2f to_pixel(const Eigen::Vector3d& p) const;
};

/// @brief A drawn map and its panels.
struct TopDownMap {
  cv::Mat image;                 //!< 8-bit BGR
  std::vector<MapPanel> panels;  //!< bottom floor first
};

/// @brief Draws the top-down map. Regions (Building::regions) are filled with
/// region_code_color and drawn on their floor (stairs also on the floors their box reaches);
/// viewpoints are dots in their region's colour, hollow when excluded; `unobstructed` edges
/// between included viewpoints on the same floor are lines.
/// @throws std::invalid_argument if config.floor names no floor of the building
TopDownMap draw_top_down_map(const sim::Building& building, const TopDownMapConfig& config = {});

}  // namespace toponav::ui
