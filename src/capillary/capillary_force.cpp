// Dispatch over the capillary force laws; doc/physics.md sections 1 and 2.
#include "capillary/capillary_force.h"

#include "capillary/laplace_table.h"
#include "capillary/willett.h"

namespace capillary {

std::optional<ForceLaw> parse_force_law(std::string_view name) {
  if (name == "willett") return ForceLaw::Willett;
  if (name == "willett/simple") return ForceLaw::WillettSimple;
  if (name == "laplace") return ForceLaw::Laplace;
  if (name == "off") return ForceLaw::Off;
  return std::nullopt;
}

const char* force_law_name(ForceLaw law) {
  switch (law) {
    case ForceLaw::Willett: return "willett";
    case ForceLaw::WillettSimple: return "willett/simple";
    case ForceLaw::Laplace: return "laplace";
    case ForceLaw::Off: break;
  }
  return "off";
}

double capillary_force(ForceLaw law, const BridgeParams& p, double volume,
                       double separation, double rupture_distance) {
  // A bridge lives while s < s_c (doc/physics.md section 3, M2).
  if (!(volume > 0.0) || separation >= rupture_distance) return 0.0;
  switch (law) {
    case ForceLaw::Willett:
      return willett_force(p, volume, separation);
    case ForceLaw::WillettSimple:
      return willett_simple_force(p, volume, separation);
    case ForceLaw::Laplace:
      return LaplaceTable::for_contact_angle(p.theta).force(p, volume, separation);
    case ForceLaw::Off:
      break;
  }
  return 0.0;
}

}  // namespace capillary
