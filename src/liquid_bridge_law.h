// capillary::BridgeLaw over LIGGGHTS' per-atom arrays: the contact physics of
// cohesion liquid/bridge (liquid::LiquidBridgeContact) for the contacts of
// the migration stages, with each grain's type and radius looked up by its
// index. The arrays move when LIGGGHTS grows them: set() before each use.
#pragma once

#include "capillary/contact_network.h"
#include "liquid_bridge_contact.h"

namespace liquid {

class LiquidBridgeLaw : public capillary::BridgeLaw {
 public:
  void set(const LiquidBridgeContact* contact, const int* type, const double* radius) {
    contact_ = contact;
    type_ = type;
    radius_ = radius;
  }
  double surface_tension() const override { return contact_->surface_tension(); }
  double rupture_distance(const capillary::Contact& c, double volume) const override {
    return contact_->rupture_distance(type_[c.i], type_[c.j], radius_[c.i], radius_[c.j], volume);
  }
  bool ruptured(const capillary::Contact& c, double volume) const override {
    return contact_->beyond_rupture(type_[c.i], type_[c.j], radius_[c.i], radius_[c.j], volume,
                                    c.gap);
  }
  double laplace_pressure(const capillary::Contact& c, double volume) const override {
    return contact_->laplace_pressure(type_[c.i], type_[c.j], radius_[c.i], radius_[c.j], volume,
                                      c.gap);
  }
  double volume_at_pressure(const capillary::Contact& c, double pressure, double* dvolume_dpressure,
                            capillary::LaplaceTable::VolumeScan* scan) const override {
    return contact_->volume_at_pressure(type_[c.i], type_[c.j], radius_[c.i], radius_[c.j],
                                        pressure, c.gap, dvolume_dpressure, scan);
  }

 private:
  const LiquidBridgeContact* contact_ = nullptr;
  const int* type_ = nullptr;
  const double* radius_ = nullptr;
};

}  // namespace liquid
