#include "capillary/liquid_balance.h"

namespace capillary {

double liquid_balance(double total, double initial, double added, double removed) {
  const double reference = initial > 0.0 ? initial : added;
  if (!(reference > 0.0)) return 0.0;
  return (total - initial - added + removed) / reference;
}

bool bridge_in_reach(double rupture_distance, double skin, double reach_factor, double Ri,
                     double Rj) {
  return rupture_distance + skin <= reach_factor * (Ri + Rj);
}

double required_reach_factor(double s_c_max, double skin, double r_min) {
  return (1.05 * s_c_max + skin) / (2.0 * r_min);
}

}  // namespace capillary
