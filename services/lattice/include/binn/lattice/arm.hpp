#pragma once
/// The two-link planar arm's joint space (thesis ch. 3.3.3): a 2-axis lattice over (θ1, θ2),
/// both axes periodic, cell (i, j) = (2π·i/n1, 2π·j/n2); θ2 is measured from link 1.
/// Workspace obstacles → forbidden joint pairs by forward kinematics of both links, each a
/// segment with a radius (a capsule).

#include <cstdint>
#include <span>
#include <vector>

#include "binn/lattice/cspace.hpp"
#include "binn/lattice/shape.hpp"

namespace binn::lattice {

struct ArmSpec {
  double l1{1.0};           ///< link lengths (m)
  double l2{1.1};
  double link_radius{0.05}; ///< half the links' width (m)
  Vec2 base{0.0, 0.0};

  /// @throws ParameterError naming the field.
  void validate() const;
};

/// A 60×60 periodic joint lattice (6° per cell), the thesis' default.
Shape arm_lattice(int cells_per_axis = 60);
/// Joint angles (radians) of a lattice cell.
double joint_angle(const Shape& joints, int axis, int index);
/// Elbow and tip positions for joint angles (radians).
Vec2 arm_elbow(const ArmSpec& arm, double th1);
Vec2 arm_tip(const ArmSpec& arm, double th1, double th2);
/// Distance from the arm's links (as segments) to a point.
double arm_distance(const ArmSpec& arm, double th1, double th2, const Vec2& p);

/// Dense occupancy of the joint lattice: 1 where either link, grown by its radius and
/// `margin`, touches one of the circular obstacles (touching counts).
std::vector<std::uint8_t> arm_cspace(const Shape& joints, const ArmSpec& arm, std::span<const Circle> obstacles,
                                     double margin = 0.0);
/// The same for circles and convex polygons (a link touches a polygon when its segment comes
/// within the link radius of it: crossing it, inside it, or near an edge).
std::vector<std::uint8_t> arm_cspace(const Shape& joints, const ArmSpec& arm, std::span<const Obstacle> obstacles,
                                     double margin = 0.0);
/// Distance from the arm's links (segments) to a convex polygon (0 when they touch or cross).
double arm_distance(const ArmSpec& arm, double th1, double th2, const Polygon& p);

}  // namespace binn::lattice
