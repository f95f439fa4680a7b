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

  capillary::ForceLaw force_law() const { return force_law_; }
  capillary::RuptureLaw rupture_law() const { return rupture_law_; }
  double surface_tension() const { return gamma_; }
  double contact_angle(int itype, int jtype) const { return theta_[pair(itype, jtype)]; }

  capillary::BridgeParams params(int itype, int jtype, double Ri, double Rj) const {
    return {Ri, Rj, contact_angle(itype, jtype), gamma_};
  }

  /// s_c of a bridge of volume V (doc/physics.md section 1, "Rupture distance").
  double rupture_distance(int itype, int jtype, double Ri, double Rj, double volume) const {
    return capillary::rupture_distance(rupture_law_, params(itype, jtype, Ri, Rj), volume);
  }

  /// Attractive capillary force [N] at gap s (s <= 0: contact value); 0 at
  /// and beyond s_c.
  double force(int itype, int jtype, double Ri, double Rj, double volume, double gap) const {
    if (force_law_ == capillary::ForceLaw::Off) return 0.0;
    const capillary::BridgeParams p = params(itype, jtype, Ri, Rj);
    if (gap <= 0.0)  // touching: the contact value, no rupture to check
      return capillary::capillary_force(force_law_, p, volume, 0.0, HUGE_VAL);
    const double s_c = capillary::rupture_distance(rupture_law_, p, volume);
    return capillary::capillary_force(force_law_, p, volume, gap, s_c);
  }

  /// Laplace pressure [Pa] (negative: suction) of the Young-Laplace bridge.
  double laplace_pressure(int itype, int jtype, double Ri, double Rj, double volume,
                          double gap) const {
    return table(itype, jtype).pressure(params(itype, jtype, Ri, Rj), volume,
                                        gap < 0.0 ? 0.0 : gap);
  }

  /// Volume of the bridge with Laplace pressure P at gap s (model M1).
  double volume_at_pressure(int itype, int jtype, double Ri, double Rj, double pressure,
                            double gap) const {
    return table(itype, jtype).volume(params(itype, jtype, Ri, Rj), pressure,
                                      gap < 0.0 ? 0.0 : gap);
  }

  /// Builds the Young-Laplace table nodes for every radius ratio of grains
  /// with radii in [rmin, rmax], so that the run itself does not pay for it.
  void prepare_tables(double rmin, double rmax) const;

  const capillary::LaplaceTable& table(int itype, int jtype) const {
    return *tables_[pair(itype, jtype)];
  }

 private:
  int pair(int itype, int jtype) const { return itype * (ntypes_ + 1) + jtype; }

  capillary::ForceLaw force_law_ = capillary::ForceLaw::Willett;
  capillary::RuptureLaw rupture_law_ = capillary::RuptureLaw::Lian;
  double gamma_ = 0.0;
  int ntypes_ = 0;
  std::vector<double> theta_;  // per type pair: mean of the two types' angles
  std::vector<const capillary::LaplaceTable*> tables_;
};

// connect_fix_liquid_bridge(), which hands this to fix liquid/bridge, is
// declared with the fix (fix_liquid_bridge.h).

}  // namespace liquid
