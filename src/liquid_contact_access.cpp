// How fix liquid/bridge reaches the bridges in LIGGGHTS: see
// liquid_contact_access.h.
#include "liquid_contact_access.h"

#include <algorithm>

#include "fix_contact_history.h"
#include "private_access.h"

namespace liquid {

void ContactAccess::connect(int volume_offset, StepContacts* pair_contacts, int groupbit) {
  volume_offset_ = volume_offset;
  groupbit_ = groupbit;
  contacts_ = pair_contacts ? pair_contacts : &own_contacts_;
  contacts_->set_group(groupbit);
}

void ContactAccess::attach(LAMMPS_NS::LAMMPS* lmp, LAMMPS_NS::PairGran* pair) {
  lmp_ = lmp;
  pair_ = pair;
  pair_list_steps = own_pass_steps = 0;
}

LAMMPS_NS::FixContactHistory* ContactAccess::history() const {
  return pair_ ? pair_->get_fix_history() : nullptr;
}

bool ContactAccess::has_history() const { return history() != nullptr; }

int ContactAccess::history_values() const { return pair_ ? pair_->dnum() : 0; }

bool ContactAccess::collect(long long step, bool pair_list_usable, bool check) {
  if (pair_list_usable && contacts_->filled_by_pair_loop(step)) {
    ++pair_list_steps;
    return !check || pair_list_matches_a_pass();
  }
  ++own_pass_steps;
  contacts_->invalidate();
  std::vector<Contact>& list = contacts();
  list.clear();  // keeps its storage
  for_each_contact([&](Contact& c) { list.push_back(c); });
  return true;
}

// LIQUID_FIX_CHECK_CONTACTS (tests): the pair loop's list must be the one
// a pass over the neighbour list gives, pair by pair and bit for bit.
bool ContactAccess::pair_list_matches_a_pass() {
  std::vector<Contact> own;
  for_each_contact([&](Contact& c) { own.push_back(c); });
  const std::vector<Contact>& pair = contacts();
  size_t k = 0;
  while (k < own.size() && k < pair.size() && own[k].i == pair[k].i && own[k].j == pair[k].j &&
         own[k].volume == pair[k].volume && own[k].r == pair[k].r && own[k].gap == pair[k].gap &&
         own[k].d[0] == pair[k].d[0] && own[k].d[1] == pair[k].d[1] && own[k].d[2] == pair[k].d[2])
    ++k;
  return k == own.size() && k == pair.size();
}

// LIGGGHTS copies the contact history from the neighbour list to the grains
// (FixContactHistory's partner arrays) before each rebuild, and a restart
// file holds that copy. A restart written during a run (`restart N`) forces a
// rebuild at the start of its step, so without this the file would hold the
// bridges of the step before, next to the films, positions and balance of
// its own step. Between runs the copy is current (post_run) and the list may
// not be built yet (after read_restart): no copy.
void ContactAccess::store_history_with_grains() {
  if (!history_in_list_ || !pair_) return;
  if (LAMMPS_NS::FixContactHistory* h = history()) h->pre_exchange();
  history_in_list_ = false;
}

void ContactAccess::rename_partners(const std::vector<std::pair<int, int>>& renamed,
                                    double* film) {
  LAMMPS_NS::FixContactHistory* h = history();
  if (!h) return;
  int** partners = detail::history_partners(h);
  const int dnum = h->get_dnum();
  const int nlocal = lmp_->atom->nlocal;
  for (int i = 0; i < nlocal; ++i)
    for (int k = 0; k < h->n_partner(i); ++k) {
      int& partner = partners[i][k];
      auto it = std::lower_bound(renamed.begin(), renamed.end(), std::make_pair(partner, 0));
      if (it != renamed.end() && it->first == partner) {
        partner = it->second;
        continue;
      }
      double* values = h->contacthistory(i, k);
      if (values[volume_offset_] > 0.0) film[i] += 0.5 * values[volume_offset_];
      for (int d = 0; d < dnum; ++d) values[d] = 0.0;
      partner = 0;  // no grain has ID 0: the entry is dropped
    }
}

void ContactAccess::add_history_halves(int i, double& carried, double& halves,
                                       double& count) const {
  LAMMPS_NS::FixContactHistory* h = history();
  if (!h) return;
  for (int k = 0; k < h->n_partner(i); ++k) {
    const double V = h->contacthistory(i, k)[volume_offset_];
    if (V <= 0.0) continue;
    carried += 0.5 * V;
    halves += 0.5 * V;
    count += 1.0;
  }
}

double ContactAccess::drop_lost_ends(int i, const std::vector<std::pair<int, int>>& kept,
                                     double* film, std::vector<int>& partners) const {
  LAMMPS_NS::FixContactHistory* h = history();
  double dropped = 0.0;
  if (!h) return dropped;
  for (int k = 0; k < h->n_partner(i); ++k) {
    const double V = h->contacthistory(i, k)[volume_offset_];
    const int partner = h->partner(i, k);
    if (V <= 0.0 || std::binary_search(kept.begin(), kept.end(), std::make_pair(i, partner)))
      continue;
    film[i] += 0.5 * V;
    dropped += 0.5 * V;
    partners.push_back(partner);
  }
  return dropped;
}

double ContactAccess::memory_usage() const {
  return static_cast<double>(contacts_->list.capacity() * sizeof(Contact));
}

}  // namespace liquid
