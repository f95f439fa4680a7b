// compute liquid/atom: liquid per grain [m^3], its film plus half of each of
// its bridges, for dumps and VTK. Doc: doc/compute_liquid_atom.md
#ifdef COMPUTE_CLASS
// For LIGGGHTS' own style generation (source-tree build, Make.sh); the
// CMake build registers the style at start-up (package_styles.cpp).
ComputeStyle(liquid/atom,ComputeLiquidAtom)
#else

#ifndef LMP_COMPUTE_LIQUID_ATOM_H
#define LMP_COMPUTE_LIQUID_ATOM_H

#include <vector>

#include "compute.h"

namespace LAMMPS_NS {

class ComputeLiquidAtom : public Compute {
 public:
  ComputeLiquidAtom(class LAMMPS*, int&, int, char**);
  ~ComputeLiquidAtom();
  void init();
  void compute_peratom();
  double memory_usage();

 private:
  class FixLiquidBridge* fix_ = nullptr;
  std::vector<double> liquid_;
  int nmax_ = 0;
  double* output_ = nullptr;
};

}  // namespace LAMMPS_NS

#endif
#endif
