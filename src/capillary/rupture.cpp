// Rupture distance laws; doc/physics.md section 1, "Rupture distance".
#include "capillary/rupture.h"

#include <cmath>

namespace capillary {

double lian_rupture_distance(double theta, double volume) {
  if (!(volume > 0.0)) return 0.0;
  // s_c = (1 + theta/2) V^(1/3)  (Lian et al. 1993).
  return (1.0 + 0.5 * theta) * std::cbrt(volume);
}

double willett_rupture_distance(double theta, double volume, double R) {
  if (!(volume > 0.0)) return 0.0;
  // s_c = (1 + theta/2) (V*^(1/3) + 0.1 V*^(2/3)) R,  V* = V / R^3
  // (Willett et al. 2000 eq. 15).
  const double cbrt_vstar = std::cbrt(volume) / R;
  return (1.0 + 0.5 * theta) * (cbrt_vstar + 0.1 * cbrt_vstar * cbrt_vstar) * R;
}

double rupture_distance(RuptureLaw law, const BridgeParams& p, double volume) {
  switch (law) {
    case RuptureLaw::Willett:
      return willett_rupture_distance(p.theta, volume,
                                      effective_radius(p.R1, p.R2));
    case RuptureLaw::Lian:
    default:
      return lian_rupture_distance(p.theta, volume);
  }
}

std::optional<RuptureLaw> parse_rupture_law(std::string_view name) {
  if (name == "lian") return RuptureLaw::Lian;
  if (name == "willett") return RuptureLaw::Willett;
  return std::nullopt;
}

const char* rupture_law_name(RuptureLaw law) {
  return law == RuptureLaw::Willett ? "willett" : "lian";
}

}  // namespace capillary
