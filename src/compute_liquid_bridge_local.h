// compute liquid/bridge/local: one row per liquid bridge, columns
//   1 ID of grain i, 2 ID of grain j, 3-5 contact point x y z [m],
//   6 volume [m^3], 7 gap [m], 8 Laplace pressure [Pa], 9 capillary force [N]
// for `dump local`; bridges with both grains in the group. Doc: doc/compute_liquid_bridge_local.md
#ifdef COMPUTE_CLASS
// For LIGGGHTS' own style generation (source-tree build, Make.sh); the
// CMake build registers the style at start-up (package_styles.cpp).
ComputeStyle(liquid/bridge/local,ComputeLiquidBridgeLocal)
#else

#ifndef LMP_COMPUTE_LIQUID_BRIDGE_LOCAL_H
#define LMP_COMPUTE_LIQUID_BRIDGE_LOCAL_H

#include <vector>

#include "compute.h"
#include "fix_liquid_bridge.h"

namespace LAMMPS_NS {

class ComputeLiquidBridgeLocal : public Compute {
 public:
  ComputeLiquidBridgeLocal(class LAMMPS*, int&, int, char**);
  ~ComputeLiquidBridgeLocal();
  void init();
  void compute_local();
  double memory_usage();

 private:
  static const int kColumns = 9;
  void keep_bridges_in_group(std::vector<FixLiquidBridge::BridgeRow>& bridges);
  FixLiquidBridge* fix_ = nullptr;
  int nmax_ = 0;
  double** rows_ = nullptr;
};

}  // namespace LAMMPS_NS

#endif
#endif
