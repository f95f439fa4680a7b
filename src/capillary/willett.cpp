// Willett et al. 2000 capillary force fits; doc/physics.md section 1.
#include "capillary/willett.h"

#include <cmath>

namespace capillary {

namespace {

// c0 + c1 L + c2 L^2 + c3 L^3 and c0 + c1 L + c2 L^2, in Estrin form (short
// dependency chains; L2 = L^2).
inline double cubic_in_L(const double* c, double L, double L2) {
  return (c[0] + c[1] * L) + L2 * (c[2] + c[3] * L);
}
inline double quadratic_in_L(const double* c, double L, double L2) {
  return (c[0] + c[1] * L) + L2 * c[2];
}

// s = 0: F* = exp(f1)  (doc/physics.md section 1).
inline double contact_star(const WillettFit& fit, double L) {
  return std::exp(cubic_in_L(fit.f1, L, L * L));
}

// ln F* = f1 - f2 exp(f3 ln S+ + f4 (ln S+)^2)  (doc/physics.md section 1).
// Far outside the fit's range (e.g. V* ~ 1e-9 at 67 deg) f2 turns negative
// and the gap term would raise F* above its contact value, without bound:
// there the contact value exp(f1) is taken (doc/capillary_willett.md, "Range").
inline double gap_star(const WillettFit& fit, double L, double lnS) {
  const double L2 = L * L;
  const double f1 = cubic_in_L(fit.f1, L, L2);
  const double f2 = quadratic_in_L(fit.f2, L, L2);
  const double f3 = cubic_in_L(fit.f3, L, L2);
  const double f4 = quadratic_in_L(fit.f4, L, L2);
  const double drop = f2 * std::exp(f3 * lnS + f4 * (lnS * lnS));
  return std::exp(f1 - (drop > 0.0 ? drop : 0.0));
}

// F = 2 pi R gamma F*, V* = V / R^3, S+ = (s/2) sqrt(R/V)  (doc/physics.md
// section 1). inv_R = 1/R is passed in so that no division is on the path.
inline double scaled_force(const WillettFit& fit, double R, double inv_R, double gamma,
                           double volume, double separation) {
  if (!(volume > 0.0)) return 0.0;
  const double scale = 2.0 * M_PI * R * gamma;
  const double L = std::log(volume * (inv_R * inv_R * inv_R));  // L = ln V*
  if (separation <= 0.0) return scale * contact_star(fit, L);
  // ln S+ = ln((s/2) sqrt(R/V)) = ln(s / (2R)) - L/2: a log, no sqrt.
  const double lnS = std::log(0.5 * separation * inv_R) - 0.5 * L;
  return scale * gap_star(fit, L, lnS);
}

}  // namespace

double WillettFit::contact_dimensionless_force(double log_volume_star) const {
  return contact_star(*this, log_volume_star);
}

double WillettFit::dimensionless_force(double log_volume_star,
                                       double log_half_gap_star) const {
  return gap_star(*this, log_volume_star, log_half_gap_star);
}

double WillettFit::force(double R, double gamma, double volume,
                         double separation) const {
  return scaled_force(*this, R, 1.0 / R, gamma, volume, separation);
}

double willett_force(const WillettFit& fit, const BridgeParams& p, double volume,
                     double separation) {
  // Derjaguin R = 2 R1 R2 / (R1 + R2) (bridge.h) and 1/R as two independent
  // divisions. Symmetric in R1, R2 bit for bit.
  const double product = p.R1 * p.R2, sum = p.R1 + p.R2;
  const double R = 2.0 * product / sum;
  const double inv_R = 0.5 * sum / product;
  return scaled_force(fit, R, inv_R, p.gamma, volume, separation);
}

double willett_force(const BridgeParams& p, double volume, double separation) {
  return willett_force(WillettFit(p.theta), p, volume, separation);  // (constexpr fit, inlined)
}

double willett_simple_force(const BridgeParams& p, double volume,
                            double separation) {
  if (!(volume > 0.0)) return 0.0;
  const double R = effective_radius(p.R1, p.R2);
  // F = 2 pi R gamma cos(theta) / (1 + 1.05 s^ + 2.5 s^^2), s^ = s sqrt(R/V)
  // (doc/physics.md section 1, Willett's simple approximation); s <= 0: s^ = 0.
  const double contact = 2.0 * M_PI * R * p.gamma * std::cos(p.theta);
  if (separation <= 0.0) return contact;
  const double sh = separation * std::sqrt(R / volume);
  return contact / (1.0 + sh * (1.05 + 2.5 * sh));
}

}  // namespace capillary
