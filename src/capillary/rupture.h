// Rupture distance of a pendular bridge: the gap s_c at and beyond which the
// bridge no longer exists (doc/physics.md section 1, "Rupture distance").
// Pure physics, no LIGGGHTS.
#pragma once

#include <optional>
#include <string_view>

#include "capillary/bridge.h"

namespace capillary {

/// Which rupture criterion to use.
enum class RuptureLaw {
  Lian,     ///< Lian et al. 1993, s_c = (1 + theta/2) V^(1/3) (default)
  Willett,  ///< Willett et al. 2000 eq. 15
};

/// Lian et al. 1993: s_c = (1 + theta/2) V^(1/3) [m], theta in rad
/// (doc/physics.md section 1). Independent of the radii. 0 for V <= 0.
double lian_rupture_distance(double theta, double volume);

/// Willett et al. 2000 eq. 15: s_c = (1 + theta/2) (V*^(1/3) + 0.1 V*^(2/3)) R,
/// V* = V / R^3, R the effective radius (doc/physics.md section 1). 0 for V <= 0.
double willett_rupture_distance(double theta, double volume, double R);

/// Rupture distance [m] of a bridge of volume V between the grains of p by the
/// chosen law (R = effective_radius(p.R1, p.R2) for Willett).
double rupture_distance(RuptureLaw law, const BridgeParams& p, double volume);

/// "lian" / "willett" (exact, lower case); std::nullopt for anything else.
std::optional<RuptureLaw> parse_rupture_law(std::string_view name);

/// The name parse_rupture_law() accepts for this law.
const char* rupture_law_name(RuptureLaw law);

}  // namespace capillary
