#include "liquid_bridge_contact.h"

#include <cmath>
#include <cstdio>

#include "error.h"
#include "lammps.h"

namespace liquid {

void LiquidBridgeContact::set_materials(LAMMPS_NS::LAMMPS* lmp, double surface_tension,
                                        const double* contact_angle, int ntypes) {
  char msg[256];
  if (!(surface_tension > 0.0)) {
    snprintf(msg, sizeof msg,
             "cohesion liquid/bridge: surfaceTension must be > 0 (got %g N/m)", surface_tension);
    lmp->error->all(FLERR, msg);
  }
  for (int t = 1; t <= ntypes; ++t) {
    const double deg = contact_angle[t] * 180.0 / M_PI;
    if (!(deg >= 0.0 && deg < 90.0)) {
      snprintf(msg, sizeof msg,
               "cohesion liquid/bridge: contactAngle of atom type %d must be in [0, 90) "
               "degrees (got %g)", t, deg);
      lmp->error->all(FLERR, msg);
    }
  }
  configure(surface_tension, contact_angle, ntypes);
}

void LiquidBridgeContact::prepare_tables(double rmin, double rmax) const {
  if (!(rmin > 0.0) || !(rmax >= rmin)) return;
  // The table's radius-ratio nodes are spaced evenly in c^(1/3), with
  // c = (R2 - R1) / (R2 + R1): sample finer than that.
  const double c_max = (rmax - rmin) / (rmax + rmin);
  const int samples = 64;
  for (int i = 1; i <= ntypes_; ++i)
    for (int j = i; j <= ntypes_; ++j)
      for (int k = 0; k <= samples; ++k) {
        const double c = c_max * std::pow(static_cast<double>(k) / samples, 3.0);
        const double R2 = rmin * (1.0 + c) / (1.0 - c);
        const capillary::BridgeParams p = params(i, j, rmin, R2);
        const double R = capillary::effective_radius(rmin, R2);
        table(i, j).pressure(p, 1e-3 * R * R * R, 0.0);  // first use builds the nodes
      }
}

}  // namespace liquid
