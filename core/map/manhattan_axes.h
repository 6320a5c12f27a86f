// The directions a map is built along (its "Manhattan frame"), read off its planes.
//
// Parking garages, like most buildings, have walls and pillar faces along two orthogonal
// horizontal directions, and floors and ceilings facing up and down. The map is cut into
// patches (balls around the centroids of cubic cells); a patch whose points lie on a plane gives a normal. Normals near the
// horizontal are walls: their azimuths, taken modulo 90 degrees, pile up at the turn of the
// building's axes about z (circular mean of four times the azimuth, then refined on the
// walls near the axes). Normals near the vertical are floors and ceilings: their mean gives
// how far the map's "up" is from z. The Manhattan rotation stage (core/localize/manhattan.h)
// needs this turn for maps that were not surveyed along x and y.
#pragma once

#include "core/base/status.h"
#include "core/geometry/point_cloud.h"

namespace camloc::map {

struct ManhattanAxesOptions {
  double patch_m = 0.5;    // planes are fitted to balls of this diameter
  int min_patch_points = 10;
  // A patch is planar when its smallest covariance eigenvalue is at most this share of the
  // middle one (a corner or a clutter patch is left out).
  double max_flatness = 0.05;
  // ... and its middle eigenvalue at least this share of the largest (not a thin sliver).
  double min_spread = 0.25;
  // ... and at most this share of its points over 3 robust sigmas off the plane (a patch
  // that holds a second surface leans).
  double max_outlier_share = 0.05;
  // Normals within this angle of the horizontal count as walls, within it of the vertical
  // as floors and ceilings (degrees).
  double class_tolerance_deg = 15;
  double inlier_deg = 5;           // a wall within this angle of an axis is on it
  int min_wall_patches = 30;       // fewer: no estimate
  double min_inlier_share = 0.3;   // a smaller share of the wall points on the axes: no estimate
  double max_tilt_deg = 1.0;       // floors further from horizontal: no estimate (z is not up)
  // A larger map is thinned to about this many points first (each point kept or not by a
  // hash of its index, so no scan pattern is picked out), which bounds the estimate's
  // time for dense maps; 0: every point.
  size_t max_points = 2'000'000;

  Status Check() const;
};

struct ManhattanAxes {
  double yaw_rad = 0;           // x and y turned by this about z; in [-pi/4, pi/4)
  double tilt_deg = 0;          // angle between the floors' mean normal and z (nan: no floors)
  int wall_patches = 0;         // planar patches classed as walls
  int floor_patches = 0;        // ... as floors or ceilings
  double inlier_share = 0;      // share of the wall points (in planar patches) within inlier_deg of an axis
  size_t points_used = 0;       // points the estimate looked at (all of them unless thinned)
};

// Fails (with the reason, in words a user can act on) when the map is empty, has too few
// walls, is not built along two orthogonal horizontal directions, or is tilted.
Result<ManhattanAxes> EstimateManhattanAxes(const PointCloud& map, const ManhattanAxesOptions& options = {});

}  // namespace camloc::map
