// Common types for one pendular liquid bridge between two spheres.
// Pure physics: no LIGGGHTS dependency. Conventions: doc/physics.md section 1.
#pragma once

#include <cmath>

namespace capillary {

/// The two grains and the liquid's material constants of one bridge (SI).
struct BridgeParams {
  double R1;     ///< radius of grain 1 [m]
  double R2;     ///< radius of grain 2 [m] (either order; functions sort)
  double theta;  ///< contact angle [rad], in [0, pi/2)
  double gamma;  ///< surface tension [N/m]
};

/// Derjaguin effective radius R = 2 R1 R2 / (R1 + R2) (doc/physics.md section 1).
inline double effective_radius(double R1, double R2) {
  return 2.0 * R1 * R2 / (R1 + R2);
}

inline double degrees_to_radians(double deg) { return deg * M_PI / 180.0; }

}  // namespace capillary
