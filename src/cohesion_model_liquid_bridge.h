// cohesion liquid/bridge: the capillary force of the pendular liquid bridge a
// contact holds, for `pair_style gran ... cohesion liquid/bridge`.
//
// The bridge's liquid volume lives in the contact history
// ("liquidBridgeVolume", 0 = no bridge). This model only reads it and applies
// the force (doc/physics.md section 1); forming, rupturing and redistributing
// bridges is fix liquid/bridge's bookkeeping (fix_liquid_bridge.h), which runs
// after the forces every step. Walls are hydrophobic: wall contacts never
// hold liquid, so in `fix wall/gran` the model does nothing.
// Doc: doc/pair_gran_cohesion_liquid_bridge.md
#ifdef COHESION_MODEL
COHESION_MODEL(COHESION_LIQUID_BRIDGE,liquid/bridge,42)
#else

#ifndef COHESION_MODEL_LIQUID_BRIDGE_H_
#define COHESION_MODEL_LIQUID_BRIDGE_H_

#include <cmath>

#include "cohesion_model_base.h"
#include "contact_models.h"
#include "global_properties.h"
#include "modify.h"
#include "update.h"

#include "capillary/capillary_force.h"
#include "capillary/rupture.h"
#include "choice_setting.h"
#include "fix_liquid_bridge.h"
#include "liquid_bridge_contact.h"
#include "step_contacts.h"

namespace liquid {
struct CapillaryForceChoices {
  // Index order = capillary::ForceLaw order.
  static constexpr const char* names[] = {"willett", "willett/simple", "laplace", "off"};
  static constexpr int count = 4;
};
struct RuptureChoices {
  // Index order = capillary::RuptureLaw order.
  static constexpr const char* names[] = {"lian", "willett"};
  static constexpr int count = 2;
};
}  // namespace liquid
LIQUID_DECLARE_CHOICE_SETTING(CapillaryForceChoices)
LIQUID_DECLARE_CHOICE_SETTING(RuptureChoices)

namespace LIGGGHTS {
namespace ContactModels {

template <>
class CohesionModel<COHESION_LIQUID_BRIDGE> : public CohesionModelBase {
 public:
  CohesionModel(LAMMPS* lmp, IContactHistorySetup* hsetup, class ContactModelBase* cmb)
      : CohesionModelBase(lmp, hsetup, cmb), is_wall_model_(cmb->is_wall()) {
    // One value per contact, no sign change when i and j swap.
    volume_offset_ = hsetup->add_history_value("liquidBridgeVolume", "0");
  }

  void registerSettings(Settings& settings) {
    liquid::register_choice(settings, "capillary_force", force_law_index_, 0,
                            liquid::CapillaryForceChoices{});
    liquid::register_choice(settings, "rupture", rupture_law_index_, 0,
                            liquid::RuptureChoices{});
  }

  // Runs at the pair_style command only; after read_restart LIGGGHTS
  // restores the pair without its keywords, so insist on the pair_style line.
  void postSettings(IContactHistorySetup*, ContactModelBase*) { settings_parsed_ = true; }

  void connectToProperties(PropertyRegistry& registry) {
    if (is_wall_model_) return;  // hydrophobic walls: nothing to read
    if (!settings_parsed_)
      error->all(FLERR, "cohesion liquid/bridge: repeat the pair_style line after read_restart "
                        "(LIGGGHTS does not store its keywords in the restart file)");
    registry.registerProperty("surfaceTension", &MODEL_PARAMS::createSurfaceTension);
    registry.registerProperty("contactAngle", &MODEL_PARAMS::createContactAngle);
    registry.connect("surfaceTension", surface_tension_, "cohesion_model liquid/bridge");
    registry.connect("contactAngle", contact_angle_, "cohesion_model liquid/bridge");
    contact_.set_laws(static_cast<capillary::ForceLaw>(force_law_index_),
                      static_cast<capillary::RuptureLaw>(rupture_law_index_));
    contact_.set_materials(lmp, surface_tension_, contact_angle_, registry.max_type());
    liquid::connect_fix_liquid_bridge(lmp, contact_, volume_offset_, &step_contacts_);
  }

  void surfacesIntersect(SurfacesIntersectData& sidata, ForceData& i_forces, ForceData& j_forces) {
    // Overlapping grains: the bridge acts with its contact value (s = 0).
    if (is_wall_model_ || !sidata.contact_history) return;
    double* const volume_slot = sidata.contact_history + volume_offset_;
    step_contacts_.record(sidata.i, sidata.j, volume_slot, sidata.delta, sidata.rsq,
                          sidata.radsum);
    const double volume = *volume_slot;
    if (volume <= 0.0) return;
    if (sidata.contact_flags) *sidata.contact_flags |= CONTACT_COHESION_MODEL;
    const double F = step_contacts_.contact_forces.contact_force(volume, [&] {
      return contact_.force(sidata.itype, sidata.jtype, sidata.radi, sidata.radj, volume, 0.0);
    });
    apply_attraction(F, sidata.en, i_forces, j_forces);
  }

  void endSurfacesIntersect(SurfacesIntersectData&, ForceData&, ForceData&) {}

  void surfacesClose(SurfacesCloseData& scdata, ForceData& i_forces, ForceData& j_forces) {
    if (is_wall_model_ || !scdata.contact_history) return;
    double* const volume_slot = scdata.contact_history + volume_offset_;
    const double volume = *volume_slot;
    if (volume <= 0.0) {
      // No bridge: let LIGGGHTS drop the contact history when it can.
      if (scdata.contact_flags) *scdata.contact_flags &= ~CONTACT_COHESION_MODEL;
      return;
    }
    // A live bridge keeps the contact (and its liquid) in the history even
    // while separated; fix liquid/bridge ruptures it past s_c.
    if (scdata.contact_flags) *scdata.contact_flags |= CONTACT_COHESION_MODEL;
    // the step's entry has r, computed as below: no second sqrt
    const liquid::StepContact* c = step_contacts_.record(scdata.i, scdata.j, volume_slot,
                                                         scdata.delta, scdata.rsq, scdata.radsum);
    const double r = c ? c->r : std::sqrt(scdata.rsq);
    const double F = contact_.force(scdata.itype, scdata.jtype, scdata.radi, scdata.radj,
                                    volume, r - scdata.radsum);
    if (F <= 0.0) return;
    double en[3];  // (c->normal() gives the same bits)
    for (int k = 0; k < 3; ++k) en[k] = scdata.delta[k] / r;
    apply_attraction(F, en, i_forces, j_forces);
    scdata.has_force_update = true;
  }

  // Each pass of the pair loop refills the step's contact list that fix
  // liquid/bridge walks after the forces (step_contacts.h).
  void beginPass(SurfacesIntersectData&, ForceData&, ForceData&) {
    if (!is_wall_model_) step_contacts_.begin_pair_pass(update->ntimestep, atom->mask, atom->nlocal);
  }
  void endPass(SurfacesIntersectData&, ForceData&, ForceData&) {}

 private:
  // en points from j to i (delta = x_i - x_j): attraction pulls i along -en.
  static void apply_attraction(double F, const double en[3], ForceData& i_forces,
                               ForceData& j_forces) {
    for (int k = 0; k < 3; ++k) {
      i_forces.delta_F[k] -= F * en[k];
      j_forces.delta_F[k] += F * en[k];
    }
  }

  bool is_wall_model_;
  bool settings_parsed_ = false;
  int volume_offset_ = 0;
  int force_law_index_ = 0;
  int rupture_law_index_ = 0;
  double surface_tension_ = 0.0;
  double* contact_angle_ = nullptr;  // per atom type, radians
  liquid::LiquidBridgeContact contact_;
  liquid::StepContacts step_contacts_;  // filled in the pair loop, read by the fix
};

}  // namespace ContactModels
}  // namespace LIGGGHTS

#endif  // COHESION_MODEL_LIQUID_BRIDGE_H_
#endif  // COHESION_MODEL
