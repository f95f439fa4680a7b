// Exact pendular bridge between two spheres from the axisymmetric
// Young-Laplace equation (doc/physics.md section 2), and its lookup table.
// Pure physics: no LIGGGHTS dependency. Method and conventions:
// doc/capillary_young_laplace.md.
#pragma once

#include <array>
#include <vector>

#include "capillary/bridge.h"

namespace capillary {

/// One solved bridge (SI units).
struct YoungLaplaceBridge {
  bool exists = false;          ///< false beyond the largest gap with a solution
  double pressure = 0.0;        ///< Laplace pressure [Pa], negative = suction
  double force = 0.0;           ///< attractive axial force [N], >= 0 (negative,
                                ///< i.e. repulsive, only for contact angles
                                ///< near 90 deg at large volume and small gap)
  double filling_angle_1 = 0.0; ///< half-filling angle on grain 1 [rad]
  double filling_angle_2 = 0.0; ///< half-filling angle on grain 2 [rad]
  double neck_radius = 0.0;     ///< smallest profile radius [m]
};

/// Direct (slow) solve on the stable branch (larger neck) for volume V and gap
/// s >= 0 (s < 0 is treated as s = 0, the contact value).
YoungLaplaceBridge solve_young_laplace(const BridgeParams& p, double volume,
                                       double separation);

/// Largest gap at which a bridge of this volume exists (its rupture distance).
double young_laplace_max_separation(const BridgeParams& p, double volume);

/// Volume of the stable bridge with Laplace pressure P (< 0) at gap s; 0 if no
/// bridge with that pressure exists at that gap (used by the suction model M1).
double young_laplace_volume(const BridgeParams& p, double pressure,
                            double separation);

// ---------------------------------------------------------------------------
// Dimensionless layer (used by LaplaceTable). Lengths are scaled by the LARGER
// radius R2, a = R1/R2 in (0, 1] is the small sphere's radius, the suction is
// u* = -P R2 / gamma and the force F* = F / (2 pi gamma R2) (doc/physics.md
// section 2). Filling angle 1 is on the small sphere.

/// One dimensionless bridge on the meridian-profile solution manifold.
struct ScaledBridge {
  double suction = 0.0;          ///< u* = -P R2 / gamma
  double filling_angle_1 = 0.0;  ///< d1 on the small sphere [rad]
  double filling_angle_2 = 0.0;  ///< d2 on the large sphere [rad]
  double gap = 0.0;              ///< D* = s / R2
  double volume = 0.0;           ///< V* = V / R2^3
  double force = 0.0;            ///< F* = F / (2 pi gamma R2), the first integral
  double neck_radius = 0.0;      ///< smallest profile radius / R2
  double profile_length = 0.0;   ///< arclength of the meridian / R2
};

/// The stable branch of the bridges of one volume, traced from contact
/// (gap 0) to rupture by pseudo-arclength continuation in (u*, d1, L), L the
/// meridian's arclength. Rupture is the first of the fold (where the stable
/// and unstable branches meet) and a branch point (the symmetry-breaking
/// bifurcation of equal spheres; doc/capillary_young_laplace.md section 3).
/// Construction costs some tens to a few hundred profile integrations (1-10
/// ms); queries a few more each.
class ScaledStableBranch {
 public:
  /// a = R1/R2 in (0, 1], contact angle theta [rad], volume V* > 0.
  /// contact_hint: the contact bridge of a nearby volume (continuation), or
  /// nullptr for a start from the toroidal approximation.
  ScaledStableBranch(double a, double theta, double volume,
                     const ScaledBridge* contact_hint = nullptr);

  /// false if the solver failed (outside its range of validity).
  bool valid() const { return valid_; }
  const ScaledBridge& contact() const { return contact_; }
  const ScaledBridge& rupture() const { return rupture_; }
  /// The rupture gap D*_max.
  double max_gap() const { return rupture_.gap; }

  /// The bridge at gap D* = max_gap (1 - w^2), w in [0, 1] (w = 1 contact,
  /// w = 0 rupture). P and F are smooth in w up to rupture.
  /// ok is set false if the corrector failed.
  ScaledBridge at_rupture_coordinate(double w, bool* ok = nullptr) const;
  /// The bridge at gap D* in [0, max_gap] (clamped).
  ScaledBridge at_gap(double gap, bool* ok = nullptr) const;

 private:
  // A point of the fixed-volume curve in the unknowns (u*, d1, L), L the
  // profile's arclength, with its unit tangent in scaled coordinates
  // (u*/scale[0], d1/scale[1], L/scale[2]).
  struct CurvePoint {
    double z[3];
    double t[3];
    double w;      // rupture coordinate sqrt(1 - D/D_max)
    double slope;  // dD*/dsigma along t
    int raw_sign;  // orientation of grad V x grad g relative to t (+1/-1)
    ScaledBridge bridge;
  };
  bool trace_to_fold();
  void step_quality(const CurvePoint& from, const CurvePoint& next, double dsigma, double* turn,
                    double* off) const;
  bool end_at_fold(double dsigma, const CurvePoint& next);
  bool end_at_branch_point(double dsigma);
  bool finish_at_rupture(CurvePoint end);
  std::array<double, 3> hermite_guess(const CurvePoint& base, const CurvePoint& end, double w,
                                      double* tau) const;
  ScaledBridge secant_along(const CurvePoint& base, double w, double sigma1, double limit,
                            bool* ok) const;
  bool point_along(const CurvePoint& from, double dsigma, CurvePoint* out) const;
  double distance(const CurvePoint& p, const CurvePoint& q) const;

  double a_, theta_, volume_;
  double scale_[3] = {1.0, 1.0, 1.0};
  bool valid_ = false;
  ScaledBridge contact_, rupture_;
  std::vector<CurvePoint> curve_;  // contact ... fold, w decreasing 1 -> 0
};

}  // namespace capillary
