// The pair loop's neighbour reach for fix liquid/bridge (doc/fix_liquid_bridge.md,
// "Neighbour list"): the contact_distance_factor that keeps every bridge up
// to max_bridge_volume in reach between the smallest grains (registered with
// LIGGGHTS at pair init), and, with `reach bridges`, the working reach that
// follows the bridges present, between the deck's own factor and the one the
// ghost cutoff was sized for at init. The sizes only: the fix sets
// LIGGGHTS' factor from them. No LIGGGHTS here.
#pragma once

#include <string>

#include "capillary/contact_network.h"
#include "fix_liquid_bridge_settings.h"
#include "liquid_bridge_contact.h"

namespace liquid {

/// Whether a LIGGGHTS fix or compute of this style reads the same
/// contact_distance_factor as the pair loop: fix wall/gran (mesh and
/// primitive walls treat a grain within (factor - 1) R as near: contact
/// history, surfacesClose) and compute pair/gran/local, wall/gran/local (list
/// the pairs within it). With any of them a working reach would change what
/// they do.
bool reads_contact_distance_factor(const std::string& style);

/// `reach`: whether the working reach follows the bridges (`bridges`, or
/// `auto` where no style of the deck reads the factor).
inline bool reach_follows_bridges(LiquidBridgeSettings::ReachMode mode, bool factor_read_elsewhere) {
  using ReachMode = LiquidBridgeSettings::ReachMode;
  return mode == ReachMode::Bridges || (mode == ReachMode::Auto && !factor_read_elsewhere);
}

class NeighbourReach {
 public:
  /// The laws s_c comes from (cohesion liquid/bridge's, at pair init).
  void set_contact(const LiquidBridgeContact* contact) { contact_ = contact; }

  /// Sizes the reach for bridges up to `max_bridge_volume` between grains of
  /// radii `rmin`..`rmax` at the largest contact angle `theta_max` [rad],
  /// with a margin of one `skin`. Returns the contact_distance_factor.
  double size_for(double max_bridge_volume, double rmin, double rmax, double theta_max,
                  double skin);
  /// The factor the rest of the deck set (neigh_modify, other models), seen
  /// before the cohesion model registers its own: the working reach never
  /// goes below it. A factor this class set itself is not a floor.
  void note_floor(double contact_distance_factor) {
    if (contact_distance_factor != set_) floor_ = contact_distance_factor;
  }
  /// At every init: LIGGGHTS' factor now (the ghost cutoff is sized for it)
  /// is the most the working reach may grow to; no working reach yet.
  void start_run(double contact_distance_factor) {
    limit_ = contact_distance_factor;
    volume_ = 0.0;
    widenings_ = 0;
  }
  /// `reach bridges`: the factor for bridges up to `volume` (at most
  /// max_bridge_volume), between the floor and the limit.
  double working_factor(double volume, double max_bridge_volume);
  /// A bridge of `outgrown_volume` outgrew the working reach (all ranks
  /// agree on it): the factor for the margin times that bridge, never less
  /// than the present working reach.
  double widened_factor(double outgrown_volume, double formation_volume,
                        double max_bridge_volume);

  /// What the migration stages need to know of the reach with LIGGGHTS'
  /// factor `factor` now and its `skin` (capillary::Reach).
  capillary::Reach reach(double factor, double skin, double max_bridge_volume) const;

  /// contact_distance_factor - 1 for bridges up to max_bridge_volume.
  double covered_gap_factor() const { return covered_gap_factor_; }
  double rmin() const { return rmin_; }
  double rmax() const { return rmax_; }
  /// The working reach's volume (0: none, max_bridge_volume's reach), the
  /// largest factor it may grow to, how often it widened in this run.
  double volume() const { return volume_; }
  double limit() const { return limit_; }
  long widenings() const { return widenings_; }

 private:
  // contact_distance_factor - 1 for bridges up to `volume` (Lian's s_c does
  // not depend on R, Willett's falls as R grows, and the reach is a factor
  // on R_i + R_j: smallest between the smallest grains), with one skin's
  // margin: LIGGGHTS keeps a pair's history at a rebuild only while its gap
  // is inside the reach, and a bridge may have stretched by up to a skin
  // since the fix last looked at it.
  double gap_factor_for(double volume) const;

  const LiquidBridgeContact* contact_ = nullptr;
  double rmin_ = 0.0, rmax_ = 0.0;  // grain radii seen at the last sizing
  double theta_max_ = 0.0;          // largest contact angle in use [rad]
  double skin_ = 0.0;
  double covered_gap_factor_ = 0.0;
  double volume_ = 0.0;      // the working reach's bridges (0: none)
  double gap_factor_ = 0.0;  // contact_distance_factor - 1 for volume_
  double floor_ = 1.0;
  double set_ = -1.0;        // the factor working_factor() gave last
  double limit_ = 1.0;
  long widenings_ = 0;
};

}  // namespace liquid
