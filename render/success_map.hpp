#pragma once
//! The success-region map of the paper's Fig. 5 and Fig. 7, seen from above: the axes are the
//! object's actual offset from its expected position [mm]; each grid cell is coloured by which
//! strategy succeeded there, with the success rate as its opacity; over it the expected object's
//! outline, the fingertips' initial footprints and their planned trajectories as arrows; a title,
//! a legend, and the areas each strategy covers with their ratio. Also a panel of several maps
//! side by side (the 2-, 3- and 5-finger maps).
//!
//! The map is drawn from plain data: the cells come from the trial database, the geometry from
//! the grasp plan; nothing in a map is drawn by hand.

#include <Eigen/Core>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "controller/grasp_plan.hpp"
#include "render/canvas.hpp"
#include "render/image.hpp"
#include "render/plot.hpp"

namespace graspctl::render {

//! One grid cell: an offset of the object and the tallies of both strategies there.
struct MapCell {
  Eigen::Vector2d offset = Eigen::Vector2d::Zero();  //!< object's offset, table x and y [m] (2)
  int adaptive_successes = 0;
  int adaptive_attempts = 0;
  int non_adaptive_successes = 0;
  int non_adaptive_attempts = 0;
};

//! Which strategies succeeded in a cell (at least once); kNotRun: no trial finished there.
enum class CellClass { kNeither, kBoth, kAdaptiveOnly, kNonAdaptiveOnly, kNotRun };

//! The class of a cell: both (green), only adaptive (red), only non-adaptive (blue), neither
//! (grey), not run (white: left blank). The console's map uses the same colours.
CellClass classify(const MapCell& cell) noexcept;
//! The opacity of a cell, 0 to 1: the success rate of what its colour says. Both: the smaller of
//! the two rates; only adaptive: the adaptive rate; only non-adaptive: the non-adaptive rate.
float cell_opacity(const MapCell& cell) noexcept;
//! The colour of a class at full opacity (kNeither: a light grey, drawn opaque; kNotRun:
//! white).
Color cell_color(CellClass c) noexcept;

//! The expected object's outline seen from above, centred on the expected position.
struct ObjectOutline {
  bool round = true;  //!< a circle of radius half_size.x(), else a rectangle
  Eigen::Vector2d half_size = Eigen::Vector2d::Zero();  //!< [m] (2)
};

//! A fingertip's footprint seen from above: a rectangle with round ends (a stadium) along its
//! angle.
struct Footprint {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();     //!< in the table plane [m] (2)
  Eigen::Vector2d half_size = Eigen::Vector2d::Zero();  //!< along and across it [m] (2)
  double angle = 0.0;                                   //!< from the table's x axis [rad]
};

//! What the two series of a map are called in its legend and its areas line. The defaults are the
//! paper's two strategies; the engines' cross-check (graspctl export engines) compares one
//! strategy's trials on the two physics engines instead.
struct SeriesNames {
  std::string first = "adaptive";        //!< the red series (MapCell's adaptive_*)
  std::string second = "non-adaptive";   //!< the blue series (MapCell's non_adaptive_*)
  std::string both = "both strategies";  //!< the green cells' "... succeed"
  friend bool operator==(const SeriesNames&, const SeriesNames&) = default;
};

//! What one map shows. Offsets and geometry are in the table plane, origin at the object's
//! expected position, x and y as in the database's offset_x_mm and offset_y_mm [m].
struct SuccessMap {
  std::string title;  //!< e.g. "glue stick, 2 fingers, top"
  double step = 0.0;  //!< grid step, the cells' edge length [m]
  std::vector<MapCell> cells;
  ObjectOutline object;
  std::vector<Footprint> footprints;
  //! the links of the fingers of the form at the open posture, seen from above (the paper's
  //! "rectangle-ellipse" shapes); drawn as outlines under the cells' colours stay visible
  std::vector<Footprint> links;
  //! Each fingertip's planned trajectory projected on the table, from its initial position to
  //! its planned grasp point [m] (points x 2); drawn with an arrow head at the end.
  std::vector<std::vector<Eigen::Vector2d>> trajectories;
  SeriesNames series;  //!< the names of what the cells' two tallies count
};

//! Takes the expected object's outline, the fingertips' initial footprints and their planned
//! trajectories from a grasp plan (its top view, in the object frame, whose x and y are the
//! map's offset axes). Only the fingers of the plan's form are drawn.
void set_plan_geometry(SuccessMap& map, const GraspPlan& plan);

//! The areas covered by each strategy: cells with a success rate of at least 50%, each worth
//! step^2 (the summaries' definition).
struct CoveredAreas {
  double adaptive = 0.0;      //!< [m^2]
  double non_adaptive = 0.0;  //!< [m^2]
  //! adaptive / non_adaptive (NaN when the non-adaptive area is zero)
  double ratio() const noexcept;
};

CoveredAreas covered_areas(const SuccessMap& map) noexcept;

//! Validates a map: a positive finite step, at least one cell, tallies with 0 <= successes <=
//! attempts, finite offsets. Throws RenderError naming the map and the field.
void validate(const SuccessMap& map);

//! The legend of a map: "both strategies succeed", "only adaptive succeeds", "only non-adaptive
//! succeeds" (with the map's series names), the expected object, the footprints, the
//! trajectories.
std::vector<LegendEntry> map_legend(const SuccessMap& map);

//! Draws one map (title, plot, areas line and, if with_legend, its legend) into rect, with font
//! size px [pixels].
void draw_success_map(Canvas& canvas, const Rect& rect, const SuccessMap& map, int px,
                      bool with_legend);

//! The pixel position of an offset [m] in a map rendered alone at width x height, for tests and
//! tools that look at a map's cells.
Eigen::Vector2d map_pixel(const SuccessMap& map, int width, int height, Eigen::Vector2d offset);

//! Renders one map alone as an image of width x height pixels.
Image render_success_map(const SuccessMap& map, int width, int height);
//! Renders the maps side by side under one title, with one legend below them; the maps must name
//! their series alike (RenderError otherwise).
Image render_map_panel(std::span<const SuccessMap> maps, const std::string& title, int width,
                       int height);

//! Renders one map and writes it as PNG (temporary file, then rename).
void write_success_map(const SuccessMap& map, const std::filesystem::path& path, int width,
                       int height);
//! Renders a panel and writes it as PNG (temporary file, then rename).
void write_map_panel(std::span<const SuccessMap> maps, const std::string& title,
                     const std::filesystem::path& path, int width, int height);

}  // namespace graspctl::render
