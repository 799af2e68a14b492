#pragma once
// The (theta3, theta4) image of an inflated obstacle box (paper section 2, eq 17): the rest
// configurations whose vertical rope [L c3 - l, L c3] under the tip (L s3 c4, L s3 s4) meets the
// box. A swung rope stays within the swing margin (horizontally) of the rest rope and within its
// z-span, so testing the rest rope against the inflated box covers every allowed swing.
//
// The same machinery maps the crane's rigid bodies (docs/compiler.md s.1b): the boom, the segment
// from the pivot to the tip along u = (sin theta3 cos theta4, sin theta3 sin theta4, cos theta3),
// grown by its radius and clearance (the capsule lies in the segment's sweep of the grown box); the
// ballast arm, the segment of length L1 along -u (the boom's image of the box reflected through the
// pivot); and a hook block at the tip (a rope of length 0).
//
// Everything here is exact (closed sets, no sampling); the tangent embedding builds on it.

#include <array>
#include <vector>

#include "boomgov/runtime/safety.hpp"

namespace boomgov {

// Exact membership of the full image (no pitch limits), boundary included.
bool image_contains(double boom_length, double rope_length, const Box& inflated, double theta3,
                    double theta4);

// Exact membership of the segment image: the segment s u, s in [0, length], meets the box
// (boundary included). Slab clipping in the box's own axes.
bool segment_image_contains(double length, const Box& grown, double theta3, double theta4);

// The box reflected through the pivot (same yaw): the ballast arm along -u meets the box iff the
// segment along u meets its reflection.
Box reflect_through_pivot(const Box& box);

// What a joint-space image is the image of.
enum class ImageBody {
  rope,     // the vertical rope [L c3 - l, L c3] under the tip (l = 0: a point at the tip)
  segment,  // the segment from the pivot to L u
};

struct Interval {
  double lo = 0.0, hi = 0.0;
};

// At most two disjoint theta3 intervals, ascending: the boom reaches a horizontal radius rho at
// theta3 = asin(rho / L) and at its mirror pi - asin(rho / L).
struct PitchSet {
  std::array<Interval, 2> interval{};
  int count = 0;
  bool empty() const { return count == 0; }
  bool contains(double theta3) const {
    for (int i = 0; i < count; ++i)
      if (interval[i].lo <= theta3 && theta3 <= interval[i].hi) return true;
    return false;
  }
};

// An inflated box seen from the crane, with the pitch limits, ready for many slice queries.
struct ImageGeometry {
  ImageBody body = ImageBody::rope;
  double boom_length = 0.0;  // L: the tip's distance (rope) or the segment's length [m]
  double rope_length = 0.0;  // l (rope) [m]
  double zmin = 0.0, zmax = 0.0;  // of the box [m]
  Vector2 centre = Vector2::Zero(), half = Vector2::Zero();  // rectangle in its own axes
  double cos_yaw = 1.0, sin_yaw = 0.0;
  // theta3 window where the rope's z-span meets [zmin, zmax], clipped to the pitch limits;
  // window_empty when that leaves nothing (the obstacle is dropped).
  double window_lo = 0.0, window_hi = 0.0;
  bool window_empty = true;
  // The same window computed with rounding guards on the acos arguments (for the cells).
  double padded_window_lo = 0.0, padded_window_hi = 0.0;
};
ImageGeometry image_geometry(double boom_length, double rope_length, double pitch_min,
                             double pitch_max, const Box& inflated);
// The segment's image: its window is the pitch range where u can point into the box within
// `length` (z of a point of the box over its distance from the pivot), clipped to the limits,
// empty when the box lies farther than `length` from the pivot.
ImageGeometry segment_image_geometry(double length, double pitch_min, double pitch_max, const Box& grown);
// Exact membership of either kind of full image (no pitch limits), boundary included.
bool geometry_contains(const ImageGeometry& image, double theta3, double theta4);

// The rectangle contains the vertical axis through the pivot: its image is a band over every yaw.
bool covers_vertical_axis(const ImageGeometry& image);
// Yaw interval [lo, hi] (hi - lo < pi, centred about the rectangle centre's azimuth, so an
// obstacle behind the crane is not cut at +-pi) of the rays that meet the rectangle.
// Only for a rectangle that does not cover the vertical axis.
Interval azimuth_interval(const ImageGeometry& image);

// Horizontal radii [lo, hi] at which the ray of azimuth theta4 meets the rectangle; false if
// it misses.
bool ray_radii(const ImageGeometry& image, double theta4, Interval& radii);
// Radii of (rectangle cut by the wedge of azimuths [a, b], 0 <= b - a < pi): the distance range
// of a convex set, so every radius in it is met by some ray of the wedge.
bool wedge_radii(const ImageGeometry& image, double a, double b, Interval& radii);

// theta3 values with L sin(theta3) in [radii] inside [window_lo, window_hi].
PitchSet pitch_set(double boom_length, const Interval& radii, double window_lo, double window_hi);
// The segment: pitches atan2(rho, z) of the points (rho, z) of [radii] x [zmin, zmax] within
// `length` of the pivot, inside the window. That set is convex and misses the pivot, so its angles
// form one interval, reached at a corner or where the circle of radius `length` crosses an edge
// (the angle is monotone along a line or an arc). One interval at most.
PitchSet segment_pitch_set(double length, const Interval& radii, double zmin, double zmax, double window_lo,
                           double window_hi);

// For a segment image every function below is the segment's: its slice, cell and yaw slice.
// The true image's theta3 slice at one yaw (within the pitch limits): its "true extent".
PitchSet pitch_slice(const ImageGeometry& image, double theta4);
// Exact outer bound of the image over the column theta4 in [a, b], widened by kCellPadding so
// that the pieces built on it contain the image also as the runtime evaluates them in doubles.
PitchSet column_cell(const ImageGeometry& image, double a, double b);
inline constexpr double kCellPadding = 1e-9;  // [rad]

// The true image's theta4 slice at one pitch (within the pitch limits): yaw arcs [lo, hi] with
// lo in [-pi, pi) and hi >= lo (hi may exceed pi). Empty outside the window.
std::vector<Interval> yaw_slice(const ImageGeometry& image, double theta3);

}  // namespace boomgov
