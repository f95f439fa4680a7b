// The pair loop's neighbour reach: see liquid_neighbour_reach.h.
#include "liquid_neighbour_reach.h"

#include <algorithm>

#include "capillary/liquid_balance.h"
#include "capillary/rupture.h"

namespace liquid {

bool reads_contact_distance_factor(const std::string& style) {
  return style.compare(0, 9, "wall/gran") == 0 || style == "pair/gran/local" ||
         style == "wall/gran/local";
}

double NeighbourReach::size_for(double max_bridge_volume, double rmin, double rmax,
                                double theta_max, double skin) {
  rmin_ = rmin;
  rmax_ = rmax;
  theta_max_ = theta_max;
  skin_ = skin;
  covered_gap_factor_ = gap_factor_for(max_bridge_volume);
  return 1.0 + covered_gap_factor_;
}

double NeighbourReach::gap_factor_for(double volume) const {
  const capillary::BridgeParams p{rmin_, rmin_, theta_max_, contact_->surface_tension()};
  const double s_c = capillary::rupture_distance(contact_->rupture_law(), p, volume);
  return capillary::required_reach_factor(s_c, skin_, rmin_);
}

double NeighbourReach::working_factor(double volume, double max_bridge_volume) {
  volume_ = std::min(volume, max_bridge_volume);
  gap_factor_ = volume_ < max_bridge_volume ? gap_factor_for(volume_) : covered_gap_factor_;
  set_ = std::min(std::max(floor_, 1.0 + gap_factor_), limit_);
  return set_;
}

double NeighbourReach::widened_factor(double outgrown_volume, double formation_volume,
                                      double max_bridge_volume) {
  const double v =
      capillary::working_reach_volume(outgrown_volume, formation_volume, max_bridge_volume);
  ++widenings_;
  return working_factor(std::max(v, volume_), max_bridge_volume);
}

// Within the bounds the reach was sized for (bridges up to sized_volume
// between grains of radius sized_radius) the stages need not compute s_c to
// know a bridge is in reach.
capillary::Reach NeighbourReach::reach(double factor, double skin,
                                       double max_bridge_volume) const {
  capillary::Reach r;
  r.factor = factor - 1.0;
  r.skin = skin;
  const bool working = volume_ > 0.0;
  if (working) r.limit = limit_ - 1.0;  // it may widen up to there
  const double sized_gap = working ? gap_factor_ : covered_gap_factor_;
  if (sized_gap > 0.0 && r.factor >= sized_gap * (1.0 - 1e-12) && rmin_ > 0.0) {
    r.sized_volume = working ? volume_ : max_bridge_volume;
    r.sized_radius = rmin_;
  }
  return r;
}

}  // namespace liquid
