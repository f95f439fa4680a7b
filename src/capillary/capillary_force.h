// Choice of capillary force law and one dispatch call per contact, with the
// rupture cut-off applied. Used by the LIGGGHTS cohesion model and by
// liquid-bridge-calc. Formulas: doc/physics.md sections 1 and 2.
#pragma once

#include <optional>
#include <string_view>

#include "capillary/bridge.h"

namespace capillary {

enum class ForceLaw {
  Willett,        ///< Willett 2000 full fit (willett_force)
  WillettSimple,  ///< Willett's simple approximation (willett_simple_force)
  Laplace,        ///< tabulated Young-Laplace solution (LaplaceTable::force)
  Off,            ///< no capillary force (bridges carry liquid only)
};

/// "willett", "willett/simple", "laplace", "off"; std::nullopt otherwise.
std::optional<ForceLaw> parse_force_law(std::string_view name);

/// The name parse_force_law() accepts for this law.
const char* force_law_name(ForceLaw law);

/// Attractive capillary force magnitude [N] of a bridge of volume V at gap s
/// (s <= 0: contact value) by the chosen law; 0 at and beyond rupture,
/// s >= rupture_distance (e.g. from rupture_distance() in rupture.h), and 0
/// for V <= 0 and for ForceLaw::Off. For ForceLaw::Laplace it is
/// LaplaceTable::for_contact_angle(p.theta).force(p, V, s), which is also 0
/// where the Young-Laplace bridge no longer exists (s >= its max_separation,
/// which may be smaller than rupture_distance) and can turn negative
/// (repulsive) only at contact angles near 90 deg; the Willett laws are >= 0.
double capillary_force(ForceLaw law, const BridgeParams& p, double volume,
                       double separation, double rupture_distance);

}  // namespace capillary
