#include "compute_liquid_bridge_local.h"

#include <algorithm>
#include <unordered_map>
#include <vector>

#include "atom.h"
#include "error.h"
#include "memory.h"
#include "modify.h"
#include "update.h"

#include "fix_liquid_bridge.h"

using namespace LAMMPS_NS;

ComputeLiquidBridgeLocal::ComputeLiquidBridgeLocal(LAMMPS* lmp, int& iarg, int narg, char** arg)
    : Compute(lmp, iarg, narg, arg) {
  if (narg != iarg)
    error->compute_error(FLERR, this,
                         "takes no arguments: compute ID group-ID liquid/bridge/local");
  local_flag = 1;
  size_local_cols = kColumns;
  size_local_rows = 0;
}

ComputeLiquidBridgeLocal::~ComputeLiquidBridgeLocal() { memory->destroy(rows_); }

void ComputeLiquidBridgeLocal::init() {
  Fix* fix = modify->find_fix_style_strict("liquid/bridge", 0);
  if (!fix) error->compute_error(FLERR, this, "requires a fix liquid/bridge in the deck");
  fix_ = static_cast<FixLiquidBridge*>(fix);
}

void ComputeLiquidBridgeLocal::compute_local() {
  invoked_local = update->ntimestep;
  std::vector<FixLiquidBridge::BridgeRow> bridges;
  fix_->bridge_rows(bridges);
  keep_bridges_in_group(bridges);
  const int n = static_cast<int>(bridges.size());
  if (n > nmax_) {
    nmax_ = n;
    memory->destroy(rows_);
    memory->create(rows_, nmax_, kColumns, "liquid/bridge/local:rows");
  }
  for (int k = 0; k < n; ++k) {
    const auto& b = bridges[k];
    double* row = rows_[k];
    row[0] = b.tag_i;
    row[1] = b.tag_j;
    row[2] = b.point[0];
    row[3] = b.point[1];
    row[4] = b.point[2];
    row[5] = b.volume;
    row[6] = b.gap;
    row[7] = b.pressure;
    row[8] = b.force;
  }
  size_local_rows = n;
  array_local = rows_;
}

// A bridge is listed when both of its grains are in the group. Rows name the
// grains by atom ID; the group masks of owned and ghost atoms give the rule
// on every rank (ghosts carry their mask), so each bridge is still listed
// exactly once world-wide.
void ComputeLiquidBridgeLocal::keep_bridges_in_group(std::vector<FixLiquidBridge::BridgeRow>& bridges) {
  if (groupbit == 1) return;  // group all
  const int n = atom->nlocal + atom->nghost;
  std::unordered_map<int, int> mask_of_tag;
  mask_of_tag.reserve(n);
  for (int i = 0; i < n; ++i) mask_of_tag[atom->tag[i]] = atom->mask[i];
  auto in_group = [&](int tag) {
    auto it = mask_of_tag.find(tag);
    return it != mask_of_tag.end() && (it->second & groupbit);
  };
  bridges.erase(std::remove_if(bridges.begin(), bridges.end(),
                               [&](const FixLiquidBridge::BridgeRow& b) {
                                 return !(in_group(b.tag_i) && in_group(b.tag_j));
                               }),
                bridges.end());
}

double ComputeLiquidBridgeLocal::memory_usage() { return nmax_ * kColumns * sizeof(double); }
