// Model M2 over a contact network: see migration_stages.h.
#include "capillary/migration_stages.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "capillary/liquid_balance.h"
#include "capillary/migration.h"

namespace capillary {

namespace {
const int kMaxEvents = GrainEvents::kMax;
const int kEventStride = GrainEvents::kStride;

// The event directions are the 3-vectors of a row (turned for images).
const std::vector<int>& event_vector_offsets() {
  static const std::vector<int> offsets = [] {
    std::vector<int> v;
    for (int k = 0; k < kMaxEvents; ++k) v.push_back(GrainEvents::direction_offset(k));
    return v;
  }();
  return offsets;
}
const std::vector<int> kNoVectors;
}  // namespace

bool check_in_reach(const Reach& reach, double volume, double rupture_distance, double Ri,
                    double Rj) {
  if (bridge_in_reach(rupture_distance, reach.skin, reach.factor, Ri, Rj)) return true;
  if (reach.limit > reach.factor &&
      bridge_in_reach(rupture_distance, reach.skin, reach.limit, Ri, Rj))
    return false;  // outgrown: the fix widens the working reach
  char msg[384];
  snprintf(msg, sizeof msg,
           "a bridge grew to %g m^3, whose rupture distance %g m plus a margin of one skin "
           "(%g m) is beyond the pair loop's reach; raise max_bridge_volume",
           volume, rupture_distance, reach.skin);
  throw StageError(msg, false);
}

double sum_with_outgrowth(Exchange& exchange, double* sums, int n, int index,
                          const ReachOutgrowth& outgrowth) {
  sums[index] = outgrowth.count;
  exchange.sum(sums, n);
  if (!(sums[index] > 0.0)) return 0.0;
  double largest = outgrowth.largest_volume;  // (rare)
  exchange.max(&largest, 1);
  return largest;
}

bool check_in_reach(const Reach& reach, const BridgeLaw& law, const Contact& c, double volume,
                    const double* radius) {
  if (reach.sized_for(volume, radius[c.i], radius[c.j])) return true;
  return check_in_reach(reach, volume, law.rupture_distance(c, volume), radius[c.i], radius[c.j]);
}

MigrationCounts MigrationStages::step(std::vector<Contact>& contacts, const Grains& grains,
                                      const MigrationParams& params) {
  begin(grains);
  double counts[3] = {0.0, 0.0, 0.0};  // ruptures, new contacts, outgrown bridges
  find_ruptures_and_contacts(contacts, grains, params.reach, counts);
  MigrationCounts done;
  done.outgrown_volume = sum_with_outgrowth(exchange_, counts, 3, 2, outgrowth_);
  done.ruptures = counts[0];
  // Where no processor has an event, the (rarer) exchange stages are skipped.
  if (counts[0] > 0.0) redistribute_ruptured_liquid(contacts, grains);
  if (counts[1] > 0.0) sum_bridges_per_grain(contacts, grains);
  if (counts[1] > 0.0) done.formations = formation_stage(contacts, grains, params.formation_volume);
  if (params.film_flow_rate > 0.0) film_flow_stage(contacts, grains, params.film_flow_rate);
  return done;
}

void MigrationStages::begin(const Grains& grains) {
  const size_t n = static_cast<size_t>(grains.n_all);
  if (events_.size() < n * kEventStride) {
    events_.resize(n * kEventStride);
    weight_sums_.resize(n * kMaxEvents);
    formation_.resize(n * 2);
    pressure_sums_.resize(n * 2);
  }
  // No event yet. Only the rows the last step wrote can hold one: the owned
  // grains it recorded, and the ghost rows its forward set (indices, not
  // grains: a rebuild may have given them to other grains since). The
  // others are zero from their allocation on.
  for (int g : recorded_) events(g).clear();
  recorded_.clear();
  for (int g = forwarded_from_; g < forwarded_to_; ++g) events(g).clear();
  forwarded_from_ = forwarded_to_ = 0;
  grain_flags_.assign(n, 0);
  new_count_.assign(grains.n_owned, 0.0);
  bridge_sum_.assign(grains.n_owned, 0.0);
}

double MigrationStages::bridge_pressure(Contact& c) const {
  if (c.pressure_volume != *c.volume) {
    c.pressure = law_.laplace_pressure(c, *c.volume);
    c.pressure_volume = *c.volume;
  }
  return c.pressure;
}

/* ------------------------- rupture --------------------------------------- */

void MigrationStages::record_event(int g, const double direction[3], double half_volume) {
  if (!flagged(g, kEvents)) {
    grain_flags_[static_cast<size_t>(g)] |= kEvents;
    recorded_.push_back(g);
  }
  events(g).record(direction, half_volume);
}

// The ghosts' rows after the events' forward: which of them hold events.
void MigrationStages::mark_forwarded_events(const Grains& grains) {
  forwarded_from_ = grains.n_owned;
  forwarded_to_ = grains.n_all;
  for (int g = grains.n_owned; g < grains.n_all; ++g)
    if (events(g).any()) grain_flags_[static_cast<size_t>(g)] |= kEvents;
}

// doc/physics.md section 3, M2 rupture: a bridge with s >= s_c gives V/2 to
// each grain end, recorded as an event with the direction of its rupture point.
void MigrationStages::find_ruptures_and_contacts(std::vector<Contact>& contacts,
                                                 const Grains& grains, const Reach& reach,
                                                 double counts[2]) {
  const double* radius = grains.radius;
  outgrowth_ = ReachOutgrowth{};
  for (Contact& c : contacts) {
    const double V = *c.volume;
    if (V <= 0.0) {
      if (c.gap < 0.0) {  // touching without a bridge: a new contact
        new_count_[c.i] += 1.0;
        grain_flags_[static_cast<size_t>(c.i)] |= kNewContacts;
        if (c.j_owned) {
          new_count_[c.j] += 1.0;
          grain_flags_[static_cast<size_t>(c.j)] |= kNewContacts;
        }
        counts[1] += c.ends();
      }
      continue;
    }
    if (c.gap > 0.0) {  // only a separated bridge can rupture
      if (!check_in_reach(reach, law_, c, V, radius)) outgrowth_.add(V);
      if (law_.ruptured(c, V)) {
        double toward_j[3], toward_i[3];
        c.toward_j(toward_j);
        record_event(c.i, toward_j, 0.5 * V);
        if (c.j_owned) {
          c.normal(toward_i);
          record_event(c.j, toward_i, 0.5 * V);
        }
        counts[0] += c.ends();
        *c.volume = 0.0;
        continue;
      }
    }
  }
}

// ... then each half goes instantly to that grain's other bridges i with
// dV_i = A (P_f - P_i) / L_i, or stays as film if there is none.
void MigrationStages::redistribute_ruptured_liquid(std::vector<Contact>& contacts,
                                                   const Grains& grains) {
  const double* radius = grains.radius;
  const double gamma = law_.surface_tension();
  const size_t n = static_cast<size_t>(grains.n_all);
  std::fill(weight_sums_.begin(), weight_sums_.begin() + n * kMaxEvents, 0.0);
  exchange_.forward_rows(events_.data(), kEventStride, &GrainEvents::used_length,
                         event_vector_offsets());
  mark_forwarded_events(grains);

  // Weight of a surviving bridge at grain end g for event k.
  auto weight = [&](int g, const double dir[3], double pressure, int k) {
    return rupture_weight(radius[g], gamma, dir, events(g).direction(k), pressure);
  };

  // Normalisation A per grain and event, summed at owned ends.
  for (Contact& c : contacts) {
    if (!(has_events(c.i) || (c.j_owned && has_events(c.j))) || *c.volume <= 0.0) continue;
    const GrainEvents ev_i = events(c.i), ev_j = events(c.j);
    const double P = bridge_pressure(c);
    double toward_j[3], toward_i[3];
    c.toward_j(toward_j);
    c.normal(toward_i);
    for (int k = 0; k < ev_i.count(); ++k)
      weight_sums_[c.i * kMaxEvents + k] += weight(c.i, toward_j, P, k);
    if (c.j_owned)
      for (int k = 0; k < ev_j.count(); ++k)
        weight_sums_[c.j * kMaxEvents + k] += weight(c.j, toward_i, P, k);
  }
  // A grain with no other bridge keeps the liquid as film.
  for (int g : recorded_) {
    const GrainEvents ev = events(g);
    for (int k = 0; k < ev.count(); ++k)
      if (weight_sums_[g * kMaxEvents + k] <= 0.0) grains.film[g] += ev.half_volume(k);
  }

  exchange_.forward_rows(weight_sums_.data(), kMaxEvents, &length_through_last_value, kNoVectors);

  // Every copy of every surviving bridge takes its share from both ends.
  for (Contact& c : contacts) {
    if (!(has_events(c.i) || has_events(c.j)) || *c.volume <= 0.0) continue;
    const double P = bridge_pressure(c);
    double toward_j[3], toward_i[3];
    c.toward_j(toward_j);
    c.normal(toward_i);
    double received = 0.0;
    for (int end = 0; end < 2; ++end) {
      const int g = end == 0 ? c.i : c.j;
      const double* dir = end == 0 ? toward_j : toward_i;
      const GrainEvents ev = events(g);
      for (int k = 0; k < ev.count(); ++k) {
        const double A = weight_sums_[g * kMaxEvents + k];
        if (A > 0.0) received += ev.half_volume(k) * weight(g, dir, P, k) / A;
      }
    }
    *c.volume += received;
  }
}

void MigrationStages::sum_bridges_per_grain(const std::vector<Contact>& contacts,
                                            const Grains&) {
  std::fill(bridge_sum_.begin(), bridge_sum_.end(), 0.0);
  for (const Contact& c : contacts) {
    if (!(flagged(c.i, kNewContacts) || (c.j_owned && flagged(c.j, kNewContacts)))) continue;
    if (*c.volume <= 0.0) continue;
    bridge_sum_[c.i] += *c.volume;
    if (c.j_owned) bridge_sum_[c.j] += *c.volume;
  }
}

/* ------------------------- formation ------------------------------------- */

// doc/physics.md section 3, M2 formation: a new contact's bridge takes its
// volume from the two grains' films first, then from their other bridges
// (formation_draw). Where no grain end supplies anything the update leaves
// every volume as it is (new ones 0, the others times exactly 1).
double MigrationStages::formation_stage(std::vector<Contact>& contacts, const Grains& grains,
                                        double formation_volume) {
  for (int g = 0; g < grains.n_owned; ++g) {
    formation_[2 * g] = formation_[2 * g + 1] = 0.0;
    if (new_count_[g] == 0.0) continue;
    const FormationDraw d =
        formation_draw(formation_volume, new_count_[g], grains.film[g], bridge_sum_[g]);
    grains.film[g] = 0.0;
    formation_[2 * g] = d.supply;
    formation_[2 * g + 1] = d.draw_fraction;
  }

  exchange_.forward_rows(formation_.data(), 2, &length_through_last_value, kNoVectors);
  for (int g = 0; g < grains.n_all; ++g)  // the grains (owned or ghosts) that supply or draw
    if (formation_[2 * g] != 0.0 || formation_[2 * g + 1] != 0.0)
      grain_flags_[static_cast<size_t>(g)] |= kFormation;

  double formed = 0.0;
  for (Contact& c : contacts) {
    // Neither end supplies nor draws (most pairs): the update below would
    // leave the volume as it is (0 + 0, or V (1 - 0 - 0)), so the walk
    // reads neither it nor the rows.
    if (!(flagged(c.i, kFormation) || flagged(c.j, kFormation))) continue;
    const double supply_i = formation_[2 * c.i], supply_j = formation_[2 * c.j];
    const double draw_i = formation_[2 * c.i + 1], draw_j = formation_[2 * c.j + 1];
    if (*c.volume <= 0.0 && c.gap < 0.0) {  // a new contact
      *c.volume = supply_i + supply_j;
      if (*c.volume > 0.0) formed += c.ends();
    } else if (*c.volume > 0.0) {
      *c.volume *= 1.0 - draw_i - draw_j;
    }
  }
  return formed;  // (a count in halves: any sum of shares is exact)
}

/* ------------------------- film flow ------------------------------------- */

// doc/physics.md section 3, film flow: dV_i/dt = mu sum_j (P_j - P_i) over
// the bridges j sharing a grain with i; per grain end this is S_g - n_g P_i.
void MigrationStages::film_flow_stage(std::vector<Contact>& contacts, const Grains& grains,
                                      double rate) {
  std::fill(pressure_sums_.begin(), pressure_sums_.begin() + 2 * grains.n_all, 0.0);
  for (Contact& c : contacts) {
    if (*c.volume <= 0.0) continue;
    const double P = bridge_pressure(c);
    pressure_sums_[2 * c.i] += P;
    pressure_sums_[2 * c.i + 1] += 1.0;
    if (c.j_owned) {
      pressure_sums_[2 * c.j] += P;
      pressure_sums_[2 * c.j + 1] += 1.0;
    }
  }
  exchange_.forward(pressure_sums_.data(), 2, kNoVectors);
  for (Contact& c : contacts) {
    const double V = *c.volume;
    if (V <= 0.0) continue;
    const double P = bridge_pressure(c);  // kept from the pass above
    const double dV = film_flow_increment(rate, pressure_sums_[2 * c.i], pressure_sums_[2 * c.i + 1],
                                          pressure_sums_[2 * c.j], pressure_sums_[2 * c.j + 1], P);
    if (!film_flow_step_stable(V, dV)) {
      char msg[384];
      snprintf(msg, sizeof msg,
               "film flow is unstable with mu dt = %g m^3/Pa (a bridge of %g m^3 would lose "
               "%g m^3 in one step); lower mu or the timestep", rate, V, -dV);
      throw StageError(msg, false);
    }
    *c.volume = V + dV;
  }
}

double MigrationStages::film_flow_stability(const std::vector<Contact>& contacts,
                                            const Grains& grains, double rate) {
  begin(grains);
  std::fill(pressure_sums_.begin(), pressure_sums_.begin() + 2 * grains.n_all, 0.0);
  for (const Contact& c : contacts) {  // bridges per owned end
    if (*c.volume <= 0.0) continue;
    pressure_sums_[2 * c.i + 1] += 1.0;
    if (c.j_owned) pressure_sums_[2 * c.j + 1] += 1.0;
  }
  exchange_.forward(pressure_sums_.data(), 2, kNoVectors);
  double worst = 0.0;
  for (const Contact& c : contacts) {
    const double V = *c.volume;
    if (V <= 0.0) continue;
    const double dPdV =
        std::fabs(law_.laplace_pressure(c, 1.01 * V) - law_.laplace_pressure(c, 0.99 * V)) /
        (0.02 * V);
    const double n = pressure_sums_[2 * c.i + 1] + pressure_sums_[2 * c.j + 1];
    worst = std::max(worst, rate * n * dPdV);
  }
  exchange_.max(&worst, 1);
  return worst;
}

double MigrationStages::memory_usage() const {
  return static_cast<double>(events_.capacity() + weight_sums_.capacity() + formation_.capacity() +
                             pressure_sums_.capacity() + new_count_.capacity() +
                             bridge_sum_.capacity()) *
         sizeof(double);
}

}  // namespace capillary
