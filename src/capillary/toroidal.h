// Toroidal (circle-meridian) approximation of a pendular bridge between two
// equal spheres, Lian et al. 1993 (doc/physics.md section 2, "Toroidal
// approximation"). A cross-check for the exact Young-Laplace solution
// (young_laplace.h) and its initial guess. Pure physics: no LIGGGHTS.
#pragma once

#include "capillary/bridge.h"

namespace capillary {

/// One toroidal bridge (SI units). All fields are doc/physics.md's symbols.
struct ToroidalBridge {
  bool exists = false;             ///< false when no toroidal bridge fits
  double half_filling_angle = 0;   ///< b [rad]
  double volume = 0;               ///< V [m^3]
  double meridian_radius = 0;      ///< r1 [m] (> 0 for a concave meridian)
  double neck_radius = 0;          ///< r2 [m]
  double pressure = 0;             ///< P = gamma (1/r2 - 1/r1) [Pa], < 0 = suction
  double force_neck = 0;           ///< F_neck = pi gamma r2 (1 + r2/r1) [N]
  double force_contact_line = 0;   ///< 2 pi gamma R sin b sin(b+theta) - pi R^2 sin^2 b P [N]
};

/// The toroidal bridge with half-filling angle b at gap s between two spheres
/// of radius R (doc/physics.md section 2). For unequal spheres R is taken as the
/// Derjaguin effective_radius(p.R1, p.R2) -- an approximation beyond
/// doc/physics.md, used only as a cross-check and initial guess. exists = false
/// if b + theta >= pi/2 (meridian no longer a concave circle) or r2 <= 0.
ToroidalBridge toroidal_bridge(const BridgeParams& p, double separation,
                               double half_filling_angle);

/// The toroidal bridge of volume V at gap s (s < 0 treated as 0): the root b
/// of V(b) = V on the branch where r2 > 0 and b + theta < pi/2, found by
/// bisection (V(b) increases with b there). exists = false if V is outside
/// what that branch can hold, and for V <= 0.
ToroidalBridge toroidal_bridge_for_volume(const BridgeParams& p, double volume,
                                          double separation);

}  // namespace capillary
