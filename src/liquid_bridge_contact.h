// The per-contact physics of cohesion liquid/bridge in LIGGGHTS terms: atom
// types and radii in, force / rupture distance / Laplace pressure out. It
// holds the material constants and the chosen laws, and delegates every
// formula to src/capillary/ (doc/physics.md sections 1 and 2). Shared by the
// cohesion model (forces) and fix liquid/bridge (rupture, redistribution).
#pragma once

#include <cmath>
#include <vector>

#include "capillary/bridge.h"
#include "capillary/capillary_force.h"
#include "capillary/laplace_table.h"
#include "capillary/rupture.h"
#include "capillary/willett.h"

namespace LAMMPS_NS {
class LAMMPS;
}

namespace liquid {

class LiquidBridgeContact {
 public:
  void set_laws(capillary::ForceLaw force_law, capillary::RuptureLaw rupture_law) {
    force_law_ = force_law;
    rupture_law_ = rupture_law;
  }

  /// Checks and stores surfaceTension [N/m] and the per-type contactAngle
  /// [rad] (index 1..ntypes); stops the run with an ERROR on bad values.
  void set_materials(LAMMPS_NS::LAMMPS* lmp, double surface_tension,
                     const double* contact_angle, int ntypes);

  /// Stores materials set_materials() has checked (no LAMMPS needed: also
  /// for benchmarks): per type pair the mean contact angle, its shared
  /// Young-Laplace table and Willett fit.
  void configure(double surface_tension, const double* contact_angle, int ntypes) {
    gamma_ = surface_tension;
    ntypes_ = ntypes;
    laws_.assign((ntypes + 1) * (ntypes + 1), PairLaws(0.0));
    for (int i = 1; i <= ntypes; ++i)
      for (int j = 1; j <= ntypes; ++j)  // unlike grains: the mean of the two contact angles
        laws_[pair(i, j)] = PairLaws(0.5 * (contact_angle[i] + contact_angle[j]));
  }

  capillary::ForceLaw force_law() const { return force_law_; }
  capillary::RuptureLaw rupture_law() const { return rupture_law_; }
  double surface_tension() const { return gamma_; }
  double contact_angle(int itype, int jtype) const { return laws_[pair(itype, jtype)].theta; }

  capillary::BridgeParams params(int itype, int jtype, double Ri, double Rj) const {
    return {Ri, Rj, contact_angle(itype, jtype), gamma_};
  }

  /// s_c of a bridge of volume V (doc/physics.md section 1, "Rupture distance").
  double rupture_distance(int itype, int jtype, double Ri, double Rj, double volume) const {
    return capillary::rupture_distance(rupture_law_, params(itype, jtype, Ri, Rj), volume);
  }

  /// gap >= rupture_distance(...), the same decision bit for bit, mostly
  /// without the cube root: a cubed comparison with a margin far above its
  /// round-off settles all but gaps within 1e-12 of s_c, which take the
  /// exact path.
  bool beyond_rupture(int itype, int jtype, double Ri, double Rj, double volume,
                      double gap) const {
    if (!(volume > 0.0)) return gap >= 0.0;  // s_c = 0
    if (gap <= 0.0) return false;            // (s_c > 0)
    // (gap / (1 + theta/2))^3 vs V: below it inside Lian's s_c, and inside
    // Willett's too (it is at least Lian's).
    const double z = gap * laws_[pair(itype, jtype)].inverse_lian_factor;
    const double cube = z * z * z;
    if (rupture_law_ == capillary::RuptureLaw::Lian && cube > (1.0 + kCubeMargin) * volume)
      return true;
    if (cube < (1.0 - kCubeMargin) * volume) return false;
    return gap >= rupture_distance(itype, jtype, Ri, Rj, volume);
  }

  /// Attractive capillary force [N] at gap s (s <= 0: contact value); 0 at
  /// and beyond s_c (capillary::capillary_force with s_c = rupture_distance(),
  /// bit for bit, with the per-pair table and fit looked up once).
  double force(int itype, int jtype, double Ri, double Rj, double volume, double gap) const {
    if (force_law_ == capillary::ForceLaw::Off || !(volume > 0.0)) return 0.0;
    if (gap > 0.0 && beyond_rupture(itype, jtype, Ri, Rj, volume, gap)) return 0.0;
    const PairLaws& m = laws_[pair(itype, jtype)];
    const capillary::BridgeParams p{Ri, Rj, m.theta, gamma_};
    switch (force_law_) {
      case capillary::ForceLaw::Willett:
        return capillary::willett_force(m.fit, p, volume, gap);
      case capillary::ForceLaw::WillettSimple:
        return capillary::willett_simple_force(p, volume, gap);
      case capillary::ForceLaw::Laplace:
        return m.table->force(p, volume, gap);
      case capillary::ForceLaw::Off:
        break;
    }
    return 0.0;
  }

  /// Laplace pressure [Pa] (negative: suction) of the Young-Laplace bridge.
  double laplace_pressure(int itype, int jtype, double Ri, double Rj, double volume,
                          double gap) const {
    return table(itype, jtype).pressure(params(itype, jtype, Ri, Rj), volume,
                                        gap < 0.0 ? 0.0 : gap);
  }

  /// Volume of the bridge with Laplace pressure P at gap s (model M1), and
  /// if dvolume_dpressure is given dV/dP at fixed gap (0 where V = 0);
  /// LaplaceTable::volume.
  /// `scan` (optional): the bridge's capillary::LaplaceTable::VolumeScan, kept
  /// between calls at the same gap (the passes of one pressure solve).
  double volume_at_pressure(int itype, int jtype, double Ri, double Rj, double pressure,
                            double gap, double* dvolume_dpressure = nullptr,
                            capillary::LaplaceTable::VolumeScan* scan = nullptr) const {
    return table(itype, jtype).volume(params(itype, jtype, Ri, Rj), pressure,
                                      gap < 0.0 ? 0.0 : gap, dvolume_dpressure, scan);
  }

  /// Builds the Young-Laplace table nodes for every radius ratio of grains
  /// with radii in [rmin, rmax], so that the run itself does not pay for it
  /// (from the on-disk cache where it holds them, laplace_table.h).
  void prepare_tables(double rmin, double rmax) const;

  const capillary::LaplaceTable& table(int itype, int jtype) const {
    return *laws_[pair(itype, jtype)].table;
  }

 private:
  // Relative margin of the cubed rupture test: far above its round-off
  // (a few 1e-16), far below any physical resolution.
  static constexpr double kCubeMargin = 1e-12;

  // What a type pair's contacts share: looked up once, not per contact.
  struct PairLaws {
    explicit PairLaws(double angle)
        : theta(angle), inverse_lian_factor(1.0 / (1.0 + 0.5 * angle)), fit(angle),
          table(&capillary::LaplaceTable::for_contact_angle(angle)) {}
    double theta;                // contact angle [rad]
    double inverse_lian_factor;  // 1 / (1 + theta/2)
    capillary::WillettFit fit;
    const capillary::LaplaceTable* table;
  };

  int pair(int itype, int jtype) const { return itype * (ntypes_ + 1) + jtype; }

  capillary::ForceLaw force_law_ = capillary::ForceLaw::Willett;
  capillary::RuptureLaw rupture_law_ = capillary::RuptureLaw::Lian;
  double gamma_ = 0.0;
  int ntypes_ = 0;
  std::vector<PairLaws> laws_;  // per type pair (index pair(i, j))
};

// connect_fix_liquid_bridge(), which hands this to fix liquid/bridge, is
// declared with the fix (fix_liquid_bridge.h).

}  // namespace liquid
