#include "compute_liquid_atom.h"

#include "atom.h"
#include "error.h"
#include "memory.h"
#include "modify.h"
#include "update.h"

#include "fix_liquid_bridge.h"

using namespace LAMMPS_NS;

ComputeLiquidAtom::ComputeLiquidAtom(LAMMPS* lmp, int& iarg, int narg, char** arg)
    : Compute(lmp, iarg, narg, arg) {
  if (narg != iarg)
    error->compute_error(FLERR, this, "takes no arguments: compute ID group-ID liquid/atom");
  peratom_flag = 1;
  size_peratom_cols = 0;
}

ComputeLiquidAtom::~ComputeLiquidAtom() { memory->destroy(output_); }

void ComputeLiquidAtom::init() {
  Fix* fix = modify->find_fix_style_strict("liquid/bridge", 0);
  if (!fix) error->compute_error(FLERR, this, "requires a fix liquid/bridge in the deck");
  fix_ = static_cast<FixLiquidBridge*>(fix);
}

void ComputeLiquidAtom::compute_peratom() {
  invoked_peratom = update->ntimestep;
  if (atom->nmax > nmax_) {
    nmax_ = atom->nmax;
    memory->destroy(output_);
    memory->create(output_, nmax_, "liquid/atom:output");
    vector_atom = output_;
  }
  fix_->liquid_per_atom(liquid_);
  for (int i = 0; i < atom->nlocal; ++i)
    output_[i] = (atom->mask[i] & groupbit) ? liquid_[i] : 0.0;
}

double ComputeLiquidAtom::memory_usage() { return nmax_ * sizeof(double); }
