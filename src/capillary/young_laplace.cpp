// Exact pendular bridge from the axisymmetric Young-Laplace equation
// (doc/physics.md section 2). Method: doc/capillary_young_laplace.md.
//
// Lengths are scaled by the larger radius R2; the small sphere (radius
// a = R1/R2) is centred at x = 0. The meridian profile is integrated in its
// arclength l with tangent angle phi (doc/physics.md section 2, written as a
// first-order system):
//   x' = cos phi,  rho' = sin phi,  phi' = cos(phi)/rho + u*,
//   W' = pi rho^2 cos phi            (W = pi * integral rho^2 dx)
// from the contact line on the small sphere, (x, rho) = (a cos d1, a sin d1),
// phi0 = d1 + theta - pi/2, to the large sphere's contact line, where
//   g = phi - pi/2 + asin(rho) + theta = 0   (so phi = pi/2 - d2 - theta,
//   rho = sin d2).
// The profile's arclength L is a third unknown and g(L) = 0 an equation, so
// that continuation follows one root of g smoothly (the first root of g is
// not always the physical end: near rupture two roots can merge, and the
// branch goes on on the second). The derivatives of the end point with respect
// to (u*, d1) are integrated alongside (forward sensitivities of the same
// Runge-Kutta steps); those with respect to L are the right-hand side. Newton
// iterations therefore need one integration each.
#include "capillary/young_laplace.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include <Eigen/Dense>

#include "capillary/toroidal.h"

namespace capillary {

namespace {

constexpr double kPi = M_PI;
// Relative tolerance of the profile integration (local error per step).
constexpr double kIntegrationTolerance = 1e-10;
// Newton convergence: relative volume residual and gap residual / V^(1/3).
constexpr double kNewtonTolerance = 1e-9;

// 1 - cos d without cancellation.
double versine(double d) {
  const double h = std::sin(0.5 * d);
  return 2.0 * h * h;
}

// Spherical cap of unit radius beyond a contact line at filling angle d:
// (pi/3)(1 - cos d)^2 (2 + cos d)   (doc/physics.md section 2). d/dd = pi sin^3 d.
double cap_volume(double d) {
  const double v = versine(d);
  return (kPi / 3.0) * v * v * (3.0 - v);
}

// ---------------------------------------------------------------------------
// Meridian profile integration with forward sensitivities.

// State: [0..3] = (xi = x - x0, rho, phi, W); [4..7] d/du*; [8..11] d/dd1.
constexpr int kFull = 12;
constexpr int kPrimal = 4;

// Right-hand side of the profile ODE and, for N = 12, of its variations.
template <int N>
inline void profile_rhs(const double* y, double u, double* f) {
  const double c = std::cos(y[2]), s = std::sin(y[2]);
  const double rho = y[1], inv_rho = 1.0 / rho;
  f[0] = c;                         // x' = cos phi
  f[1] = s;                         // rho' = sin phi
  f[2] = c * inv_rho + u;           // phi' = cos(phi)/rho + u*
  f[3] = kPi * rho * rho * c;       // W' = pi rho^2 cos phi
  if constexpr (N == kFull) {
    for (int k = 0; k < 2; ++k) {
      const double* dy = y + 4 + 4 * k;
      double* df = f + 4 + 4 * k;
      df[0] = -s * dy[2];
      df[1] = c * dy[2];
      df[2] = -s * inv_rho * dy[2] - c * inv_rho * inv_rho * dy[1] + (k == 0 ? 1.0 : 0.0);
      df[3] = kPi * rho * (2.0 * c * dy[1] - rho * s * dy[2]);
    }
  }
}

// One Dormand-Prince 5(4) step; k1 = f(y) on entry (FSAL), k7 = f(y_new) on
// exit; err = the embedded error estimate of the primal components.
template <int N>
void dp5_step(const double* y, const double* k1, double h, double u,
              double* y_new, double* k7, double* err) {
  constexpr double a21 = 1.0 / 5, a31 = 3.0 / 40, a32 = 9.0 / 40, a41 = 44.0 / 45,
                   a42 = -56.0 / 15, a43 = 32.0 / 9, a51 = 19372.0 / 6561,
                   a52 = -25360.0 / 2187, a53 = 64448.0 / 6561, a54 = -212.0 / 729,
                   a61 = 9017.0 / 3168, a62 = -355.0 / 33, a63 = 46732.0 / 5247,
                   a64 = 49.0 / 176, a65 = -5103.0 / 18656, b1 = 35.0 / 384,
                   b3 = 500.0 / 1113, b4 = 125.0 / 192, b5 = -2187.0 / 6784,
                   b6 = 11.0 / 84, e1 = 71.0 / 57600, e3 = -71.0 / 16695,
                   e4 = 71.0 / 1920, e5 = -17253.0 / 339200, e6 = 22.0 / 525,
                   e7 = -1.0 / 40;
  double t[N], k2[N], k3[N], k4[N], k5[N], k6[N];
  for (int i = 0; i < N; ++i) t[i] = y[i] + h * a21 * k1[i];
  profile_rhs<N>(t, u, k2);
  for (int i = 0; i < N; ++i) t[i] = y[i] + h * (a31 * k1[i] + a32 * k2[i]);
  profile_rhs<N>(t, u, k3);
  for (int i = 0; i < N; ++i) t[i] = y[i] + h * (a41 * k1[i] + a42 * k2[i] + a43 * k3[i]);
  profile_rhs<N>(t, u, k4);
  for (int i = 0; i < N; ++i)
    t[i] = y[i] + h * (a51 * k1[i] + a52 * k2[i] + a53 * k3[i] + a54 * k4[i]);
  profile_rhs<N>(t, u, k5);
  for (int i = 0; i < N; ++i)
    t[i] = y[i] + h * (a61 * k1[i] + a62 * k2[i] + a63 * k3[i] + a64 * k4[i] + a65 * k5[i]);
  profile_rhs<N>(t, u, k6);
  for (int i = 0; i < N; ++i)
    y_new[i] = y[i] + h * (b1 * k1[i] + b3 * k3[i] + b4 * k4[i] + b5 * k5[i] + b6 * k6[i]);
  profile_rhs<N>(y_new, u, k7);
  for (int i = 0; i < kPrimal; ++i)
    err[i] = h * (e1 * k1[i] + e3 * k3[i] + e4 * k4[i] + e5 * k5[i] + e6 * k6[i] + e7 * k7[i]);
}

// End condition on the large sphere (doc/physics.md section 2): the contact
// angle with the unit sphere through (x, rho) is theta when g = 0.
inline double end_condition(const double* y, double theta) {
  return y[2] - 0.5 * kPi + std::asin(std::min(y[1], 1.0)) + theta;
}

// Gap D* of the unit sphere whose contact line would be at this point:
// D* = x + cos d2 - 1 - a = xi - a (1 - cos d1) - (1 - cos d2), rho = sin d2.
inline double candidate_gap(const double* y, double a_versine_d1) {
  const double r2 = y[1] * y[1];
  return y[0] - a_versine_d1 - r2 / (1.0 + std::sqrt(std::max(0.0, 1.0 - r2)));
}

// Unknowns of one profile: suction u*, filling angle d1 on the small sphere
// and the meridian's arclength L up to the large sphere's contact line.
using Unknowns = Eigen::Vector3d;
constexpr int kU = 0, kD1 = 1, kL = 2;

// The end of one profile at l = L and the derivatives of (V*, D*, g) with
// respect to (u*, d1, L).
struct ProfileEnd {
  bool valid = false;
  ScaledBridge bridge;
  double g = 0.0;            // end condition; 0 on a solution
  Eigen::RowVector3d dV, dD, dg;
  int failure = 0;           // diagnostics: why not valid
};

// Neck inside a step where phi crosses 0 upwards: u* rho^2/2 + rho - F* = 0
// (first integral at phi = 0, doc/physics.md section 2).
double interior_neck(double u, double F) {
  return 2.0 * F / (1.0 + std::sqrt(std::max(0.0, 1.0 + 2.0 * u * F)));
}

// Fills the bridge at the end state y (12 components) and the derivatives.
void finish_profile(double a, double theta, double u, double d1, double L, double neck,
                    const double* y, ProfileEnd* end) {
  double f[kFull];
  profile_rhs<kFull>(y, u, f);
  const double rho = y[1];
  const double cos_d2 = std::sqrt(1.0 - rho * rho);
  ScaledBridge& b = end->bridge;
  const double rho0 = a * std::sin(d1);
  b.suction = u;
  b.filling_angle_1 = d1;
  b.filling_angle_2 = std::asin(rho);
  b.gap = candidate_gap(y, a * versine(d1));
  // V* = pi int rho^2 dx - a^3 cap(d1) - cap(d2)   (doc/physics.md section 2)
  b.volume = y[3] - a * a * a * cap_volume(d1) - cap_volume(b.filling_angle_2);
  // F* = rho0 cos(phi0) + u* rho0^2 / 2, cos(phi0) = sin(d1 + theta)
  b.force = rho0 * std::sin(d1 + theta) + 0.5 * u * rho0 * rho0;
  b.neck_radius = std::min(neck, rho);
  b.profile_length = L;
  end->g = end_condition(y, theta);
  // Derivatives: the end state moves with (u*, d1) through the sensitivities
  // and with L through the right-hand side; d(d2) = d(rho) / cos d2,
  // d cap(d)/dd = pi sin^3 d.
  const double* dy[3] = {y + 4, y + 8, f};
  for (int k = 0; k < 3; ++k) {
    const double dd2 = dy[k][1] / cos_d2;
    end->dD[k] = dy[k][0] - rho * dd2;
    end->dV[k] = dy[k][3] - kPi * rho * rho * rho * dd2;
    end->dg[k] = dy[k][2] + dd2;
  }
  const double s1 = std::sin(d1);
  end->dD[kD1] -= a * s1;
  end->dV[kD1] -= kPi * a * a * a * s1 * s1 * s1;
  end->valid = true;
}

// The step length in (0, h] from y at which g = 0 (g(0) = g0, g(h) = gh of
// opposite signs): Illinois iteration on single Runge-Kutta steps.
double step_to_end(const double* y, const double* k1, double h, double u, double theta,
                   double g0, double gh) {
  double ha = 0.0, hb = h, ga = g0, gb = gh;
  int side = 0;
  double y_try[kPrimal], k_try[kPrimal], e_try[kPrimal];
  for (int it = 0; it < 100 && hb - ha > 1e-15 * h; ++it) {
    const double hc = (ha * gb - hb * ga) / (gb - ga);
    dp5_step<kPrimal>(y, k1, hc, u, y_try, k_try, e_try);
    const double gc = end_condition(y_try, theta);
    if (std::fabs(gc) < 1e-15) return hc;
    if ((gc < 0.0) == (ga < 0.0)) {
      ha = hc;
      ga = gc;
      if (side == -1) gb *= 0.5;
      side = -1;
    } else {
      hb = hc;
      gb = gc;
      if (side == 1) ga *= 0.5;
      side = 1;
    }
  }
  return 0.5 * (ha + hb);
}

// Integrates the profile of (u*, d1) to arclength L, or, if find_end, to the
// first root of g beyond the start region (sets *L): the initial guess of L
// for a new solution. Profiles that pinch, curl back, or grow wider than the
// large sphere are rejected.
ProfileEnd integrate_profile(double a, double theta, double u, double d1, double L,
                             bool find_end = false) {
  ProfileEnd end;
  if (!(d1 > 0.0) || d1 >= 0.5 * kPi || !(find_end || L > 0.0)) return end;
  const double rho0 = a * std::sin(d1);
  const double phi0 = d1 + theta - 0.5 * kPi;
  const double a_versine_d1 = a * versine(d1);
  double y[kFull] = {0.0, rho0, phi0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, a * std::cos(d1), 1.0, 0.0};
  const double F0 = rho0 * std::cos(phi0) + 0.5 * u * rho0 * rho0;
  // find_end: zeros of g at a gap below this floor are the spurious "mirror
  // sphere" ends next to the start (deep overlap); half their depth.
  const double gap_floor =
      -0.5 * (a_versine_d1 + rho0 * rho0 / (1.0 + std::sqrt(1.0 - rho0 * rho0)));
  const double scale = 1.0 / (1.0 / rho0 + std::fabs(u));  // meridian length scale
  const double tol = kIntegrationTolerance;
  const double max_length = find_end ? 20.0 : L;
  double k1[kFull], y_new[kFull], k7[kFull], err[kPrimal];
  profile_rhs<kFull>(y, u, k1);
  double h = 0.05 * scale, l = 0.0, neck = rho0;
  double g_old = end_condition(y, theta);
  for (int step = 0; step < 50000; ++step) {
    h = std::min(h, 0.25 / (1.0 / y[1] + std::fabs(u)));
    const bool last = !find_end && l + h >= max_length;
    if (last) h = max_length - l;
    dp5_step<kFull>(y, k1, h, u, y_new, k7, err);
    const double err_norm = std::max(
        {std::fabs(err[0]) / (tol * scale), std::fabs(err[1]) / (tol * scale),
         std::fabs(err[2]) / tol,
         std::fabs(err[3]) / (tol * (std::fabs(y_new[3]) + scale * rho0 * rho0))});
    if (!(err_norm <= 1.0) || !(y_new[1] > 0.0)) {
      h *= (err_norm > 1.0 && std::isfinite(err_norm)) ? std::max(0.1, 0.9 * std::pow(err_norm, -0.2))
                                                      : 0.25;
      if (h < 1e-13 * scale) { end.failure = 1; return end; }
      continue;
    }
    const double g_new = end_condition(y_new, theta);
    double h_taken = h;
    bool done = last;
    if (find_end && (g_old < 0.0) != (g_new < 0.0) &&
        candidate_gap(y_new, a_versine_d1) >= gap_floor) {
      h_taken = step_to_end(y, k1, h, u, theta, g_old, g_new);
      dp5_step<kFull>(y, k1, h_taken, u, y_new, k7, err);
      done = true;
    }
    if (y[2] < 0.0 && y_new[2] >= 0.0) neck = std::min(neck, interior_neck(u, F0));
    l += h_taken;
    std::copy(y_new, y_new + kFull, y);
    std::copy(k7, k7 + kFull, k1);
    g_old = g_new;
    if (y[1] >= 1.0) { end.failure = 3; return end; }                 // wider than sphere 2
    if (std::fabs(y[2]) > 0.95 * kPi) { end.failure = 4; return end; }  // curls back
    if (y[1] < 1e-6 * rho0) { end.failure = 6; return end; }          // pinches
    if (done) {
      finish_profile(a, theta, u, d1, l, neck, y, &end);
      return end;
    }
    if (find_end && l > max_length) { end.failure = 5; return end; }
    neck = std::min(neck, y[1]);
    const double grow = err_norm > 0.0 ? 0.9 * std::pow(err_norm, -0.2) : 5.0;
    h *= std::min(5.0, std::max(0.2, grow));
  }
  end.failure = 7;
  return end;
}

ProfileEnd integrate_profile(double a, double theta, const Unknowns& z) {
  return integrate_profile(a, theta, z[kU], z[kD1], z[kL]);
}

// ---------------------------------------------------------------------------
// Newton iterations on the manifold of profiles. Equations: V*(z) = V,
// g(z) = 0, and either D*(z) = D (gap constraint) or t . (zeta - zeta_pred) = 0
// with zeta = z / scale (pseudo-arclength constraint).

struct Constraint {
  bool on_gap = true;
  double gap = 0.0;            // target D* if on_gap
  Eigen::Vector3d normal;      // hyperplane normal in scaled coordinates
  Eigen::Vector3d point;       // hyperplane point (unscaled)
};

struct Scales {
  Eigen::Vector3d z;   // typical sizes of (u*, d1, L)
  double length;       // typical gap, V^(1/3)
};

Eigen::Vector3d residual(const ProfileEnd& e, double volume, const Constraint& c,
                         const Scales& s, const Unknowns& z) {
  const double r1 = c.on_gap ? (e.bridge.gap - c.gap) / s.length
                             : c.normal.dot((z - c.point).cwiseQuotient(s.z));
  return {(e.bridge.volume - volume) / volume, r1, e.g};
}

Eigen::Matrix3d jacobian(const ProfileEnd& e, double volume, const Constraint& c,
                         const Scales& s) {
  Eigen::Matrix3d J;
  J.row(0) = e.dV / volume;
  if (c.on_gap) J.row(1) = e.dD / s.length;
  else J.row(1) = c.normal.cwiseQuotient(s.z).transpose();
  J.row(2) = e.dg;
  return J;
}

// Damped Newton: step limits keep d1 and L positive and u* moderate;
// backtracking on the residual norm. Returns an invalid end on failure.
ProfileEnd newton_solve(double a, double theta, double volume, const Constraint& c,
                        const Scales& s, Unknowns z, int max_iter = 30) {
  ProfileEnd e = integrate_profile(a, theta, z);
  if (!e.valid) return e;
  double norm = residual(e, volume, c, s, z).norm();
  for (int it = 0; it < max_iter && norm > kNewtonTolerance; ++it) {
    const Eigen::Matrix3d J = jacobian(e, volume, c, s);
    Eigen::Vector3d dz = J.fullPivLu().solve(-residual(e, volume, c, s, z));
    if (!dz.allFinite()) return ProfileEnd{};
    const double limit = std::min({1.0, 0.5 * (std::fabs(z[kU]) + s.z[kU]) / std::fabs(dz[kU]),
                                   0.3 * z[kD1] / std::fabs(dz[kD1]),
                                   0.3 * z[kL] / std::fabs(dz[kL])});
    dz *= limit;
    bool accepted = false;
    for (int half = 0; half < 12 && !accepted; ++half, dz *= 0.5) {
      const Unknowns trial = z + dz;
      const ProfileEnd t = integrate_profile(a, theta, trial);
      if (!t.valid) continue;
      const double tn = residual(t, volume, c, s, trial).norm();
      if (tn < norm) {
        z = trial;
        e = t;
        norm = tn;
        accepted = true;
      }
    }
    if (!accepted) break;
  }
  return norm < 1e3 * kNewtonTolerance ? e : ProfileEnd{};
}

Unknowns unknowns_of(const ScaledBridge& b) {
  return {b.suction, b.filling_angle_1, b.profile_length};
}

// Typical sizes: suction of a meridian of radius ~ rho0^2/2 or the suction
// itself, the filling angle, the arclength, and V^(1/3) for gaps.
Scales scales_of(double a, const Unknowns& z, double volume) {
  const double rho0 = a * std::sin(z[kD1]);
  return {Eigen::Vector3d(std::max(std::fabs(z[kU]), 1.0 / rho0), z[kD1], z[kL]),
          std::cbrt(volume)};
}

Constraint gap_constraint(double gap) {
  Constraint c;
  c.on_gap = true;
  c.gap = gap;
  return c;
}

// Newton on (V*, D*, g) from (u*, d1); L from the first root of g.
ProfileEnd solve_from_guess(double a, double theta, double volume, double gap, double u,
                            double d1) {
  const ProfileEnd first = integrate_profile(a, theta, u, d1, 0.0, true);
  if (!first.valid) return first;
  const Unknowns z(u, d1, first.bridge.profile_length);
  return newton_solve(a, theta, volume, gap_constraint(gap), scales_of(a, z, volume), z);
}

// Initial guess (u*, d1) for the contact bridge (D* = 0) of volume V* from the
// toroidal approximation with the Derjaguin radius (toroidal.h); d1 from the
// equal contact-line radius a sin d1 = R_eff sin b.
bool toroidal_guess(double a, double theta, double volume, double* u, double* d1) {
  const BridgeParams p{a, 1.0, theta, 1.0};
  const ToroidalBridge t = toroidal_bridge_for_volume(p, volume, 0.0);
  if (!t.exists) return false;
  const double R = effective_radius(a, 1.0);
  *u = -t.pressure;
  *d1 = std::asin(std::min(0.95, R * std::sin(t.half_filling_angle) / a));
  return true;
}

// Contact bridges by continuation in ln V* from `start` up to `volume`, with
// the tangent predictor at fixed D* = 0.
ProfileEnd continue_contact_in_volume(double a, double theta, ProfileEnd e, double volume) {
  double vol = e.bridge.volume;
  double step = 0.5;  // in ln V*
  while (vol < volume * (1.0 - 1e-12) && step > 1e-3) {
    const double next = std::min(volume, vol * std::exp(step));
    Eigen::Matrix3d J;
    J << e.dV, e.dD, e.dg;
    const Unknowns z = unknowns_of(e.bridge);
    const Unknowns pred = z + J.fullPivLu().solve(Eigen::Vector3d(next - vol, 0.0, 0.0));
    const ProfileEnd n = (pred[kD1] > 0 && pred[kL] > 0)
                             ? newton_solve(a, theta, next, gap_constraint(0.0),
                                            scales_of(a, pred, next), pred)
                             : ProfileEnd{};
    if (n.valid) {
      e = n;
      vol = next;
      step = std::min(1.0, step * 1.5);
    } else {
      step *= 0.5;
    }
  }
  return vol >= volume * (1.0 - 1e-12) ? e : ProfileEnd{};
}

// The contact bridge (D* = 0) of volume V*: Newton from the hint (scaled by
// u* ~ V^-1/2, d1 ~ V^1/4) or the toroidal guess; if that fails, continuation
// in ln V* from a small bridge where the toroidal guess is accurate.
ProfileEnd contact_bridge(double a, double theta, double volume, const ScaledBridge* hint) {
  if (hint && hint->volume > 0.0) {
    const double ratio = volume / hint->volume;
    const ProfileEnd e = solve_from_guess(a, theta, volume, 0.0,
                                          hint->suction * std::pow(ratio, -0.5),
                                          hint->filling_angle_1 * std::pow(ratio, 0.25));
    if (e.valid) return e;
  }
  double u, d1;
  if (toroidal_guess(a, theta, volume, &u, &d1)) {
    const ProfileEnd e = solve_from_guess(a, theta, volume, 0.0, u, d1);
    if (e.valid) return e;
  }
  const double b0 = std::min(0.1, 0.3 * (0.5 * kPi - theta));
  const ToroidalBridge t0 = toroidal_bridge(BridgeParams{a, 1.0, theta, 1.0}, 0.0, b0);
  if (!t0.exists) return ProfileEnd{};
  const double vol0 = std::min(t0.volume, volume);
  if (!toroidal_guess(a, theta, vol0, &u, &d1)) return ProfileEnd{};
  const ProfileEnd e0 = solve_from_guess(a, theta, vol0, 0.0, u, d1);
  if (!e0.valid) return e0;
  return continue_contact_in_volume(a, theta, e0, volume);
}

// Unit tangent of the fixed-volume curve in scaled coordinates: orthogonal to
// grad V* and grad g. Oriented along `along` if given, else towards larger D*.
// *flipped: the raw normal grad V* x grad g points against `along`, i.e. the
// walk has crossed a branch point of the curve (where the two gradients are
// parallel and the raw tangent changes sign).
Eigen::Vector3d curve_tangent(const ProfileEnd& e, const Eigen::Vector3d& scale,
                              const Eigen::Vector3d* along, bool* flipped = nullptr) {
  const Eigen::Vector3d gV = e.dV.transpose().cwiseProduct(scale);
  const Eigen::Vector3d gg = e.dg.transpose().cwiseProduct(scale);
  Eigen::Vector3d t = gV.cross(gg).normalized();
  const double dir = along ? t.dot(*along) : e.dD.transpose().cwiseProduct(scale).dot(t);
  if (flipped) *flipped = dir < 0.0;
  return dir < 0.0 ? Eigen::Vector3d(-t) : t;
}

// dD*/dsigma along the tangent (zero at the fold).
double gap_slope(const ProfileEnd& e, const Eigen::Vector3d& scale, const Eigen::Vector3d& t) {
  return e.dD.transpose().cwiseProduct(scale).dot(t);
}

// Cubic Hermite basis on [0, 1].
struct HermiteBasis {
  double h00, h10, h01, h11;
  explicit HermiteBasis(double t) {
    const double t2 = t * t, t3 = t2 * t;
    h00 = 2 * t3 - 3 * t2 + 1;
    h10 = t3 - 2 * t2 + t;
    h01 = -2 * t3 + 3 * t2;
    h11 = t3 - t2;
  }
};

}  // namespace

// ---------------------------------------------------------------------------
// ScaledStableBranch: the fixed-volume curve from contact to the fold.

ScaledStableBranch::ScaledStableBranch(double a, double theta, double volume,
                                       const ScaledBridge* contact_hint)
    : a_(a), theta_(theta), volume_(volume) {
  if (!(a > 0.0 && a <= 1.0) || !(volume > 0.0) || !(theta >= 0.0 && theta < 0.5 * kPi)) return;
  const ProfileEnd c = contact_bridge(a, theta, volume, contact_hint);
  if (!c.valid) return;
  contact_ = c.bridge;
  const Unknowns z = unknowns_of(c.bridge);
  const Scales s = scales_of(a, z, volume);
  for (int i = 0; i < 3; ++i) scale_[i] = s.z[i];
  bool flipped = false;
  const Eigen::Vector3d t = curve_tangent(c, s.z, nullptr, &flipped);
  CurvePoint p0;
  for (int i = 0; i < 3; ++i) {
    p0.z[i] = z[i];
    p0.t[i] = t[i];
  }
  p0.w = 1.0;
  p0.raw_sign = flipped ? -1 : 1;
  p0.slope = gap_slope(c, s.z, t);
  p0.bridge = c.bridge;
  curve_.push_back(p0);
  valid_ = trace_to_fold();
}

double ScaledStableBranch::distance(const CurvePoint& p, const CurvePoint& q) const {
  double d2 = 0.0;
  for (int i = 0; i < 3; ++i) {
    const double d = (p.z[i] - q.z[i]) / scale_[i];
    d2 += d * d;
  }
  return std::sqrt(d2);
}

// Predictor along from's tangent by dsigma, corrector on the hyperplane
// orthogonal to it; the new tangent is oriented like from's.
bool ScaledStableBranch::point_along(const CurvePoint& from, double dsigma,
                                     CurvePoint* out) const {
  const Eigen::Vector3d scale(scale_[0], scale_[1], scale_[2]);
  const Eigen::Vector3d t(from.t[0], from.t[1], from.t[2]);
  const Unknowns z0(from.z[0], from.z[1], from.z[2]);
  Constraint c;
  c.on_gap = false;
  c.normal = t;
  c.point = z0 + dsigma * t.cwiseProduct(scale);
  if (!(c.point[kD1] > 0.0) || !(c.point[kL] > 0.0)) return false;
  const ProfileEnd e = newton_solve(a_, theta_, volume_, c, {scale, std::cbrt(volume_)}, c.point, 12);
  if (!e.valid) return false;
  bool flipped = false;
  const Eigen::Vector3d tn = curve_tangent(e, scale, &t, &flipped);
  out->raw_sign = flipped ? -1 : 1;
  const Unknowns z = unknowns_of(e.bridge);
  for (int i = 0; i < 3; ++i) {
    out->z[i] = z[i];
    out->t[i] = tn[i];
  }
  out->slope = gap_slope(e, scale, tn);
  out->w = 0.0;  // set once the fold is known
  out->bridge = e.bridge;
  return true;
}

// Turning angle of the tangent from `from` to `next` and the corrector's
// distance from the predictor (scaled coordinates).
void ScaledStableBranch::step_quality(const CurvePoint& from, const CurvePoint& next,
                                      double dsigma, double* turn, double* off) const {
  double cos_turn = 0.0, off2 = 0.0;
  for (int i = 0; i < 3; ++i) {
    cos_turn += from.t[i] * next.t[i];
    const double pred = from.z[i] + dsigma * from.t[i] * scale_[i];
    off2 += std::pow((next.z[i] - pred) / scale_[i], 2);
  }
  *turn = std::acos(std::clamp(cos_turn, -1.0, 1.0));
  *off = std::sqrt(off2);
}

bool ScaledStableBranch::trace_to_fold() {
  // Walk from contact towards larger gaps until dD*/dsigma changes sign. A
  // step is accepted only if the tangent turned by less than kMaxTurn and the
  // corrector stayed close to the predictor, so the walk cannot jump across a
  // tight turn of the curve onto another part of the solution manifold.
  constexpr double kMaxTurn = 0.1;     // rad per step
  constexpr double kMaxCorrector = 0.25;  // corrector distance / dsigma
  double dsigma = 0.05;
  for (int step = 0; step < 2000; ++step) {
    CurvePoint next;
    const CurvePoint& from = curve_.back();
    double turn = 0.0, off = 0.0;
    const bool accepted = point_along(from, dsigma, &next) &&
                          (step_quality(from, next, dsigma, &turn, &off),
                           turn < kMaxTurn && off < kMaxCorrector * dsigma);
    if (!accepted) {
      dsigma *= 0.5;
      if (dsigma < 1e-7) return false;
      continue;
    }
    if (next.raw_sign != from.raw_sign) return end_at_branch_point(dsigma);
    if (next.slope > 0.0) {
      curve_.push_back(next);
      if (turn < 0.3 * kMaxTurn) dsigma = std::min(0.2, dsigma * 1.5);
      continue;
    }
    return end_at_fold(dsigma, next);
  }
  return false;
}

// The fold lies between curve_.back() (slope > 0) and `next`, dsigma further
// on (slope <= 0): Illinois on sigma for dD*/dsigma = 0.
bool ScaledStableBranch::end_at_fold(double dsigma, const CurvePoint& next) {
  const CurvePoint base = curve_.back();
  double sa = 0.0, sb = dsigma, qa = base.slope, qb = next.slope;
  CurvePoint fold = next;
  int side = 0;
  for (int it = 0; it < 60; ++it) {
    const double sc = (sa * qb - sb * qa) / (qb - qa);
    if (!point_along(base, sc, &fold)) return false;
    const double qc = fold.slope;
    if (std::fabs(qc) < 1e-10 * std::fabs(base.slope) || sb - sa < 1e-10) break;
    if (qc > 0.0) {
      sa = sc;
      qa = qc;
      if (side == -1) qb *= 0.5;
      side = -1;
    } else {
      sb = sc;
      qb = qc;
      if (side == 1) qa *= 0.5;
      side = 1;
    }
  }
  return finish_at_rupture(fold);
}

// The walk from curve_.back() by dsigma crossed a branch point (the
// symmetry-breaking bifurcation of equal spheres, or the crossing with the
// cylinder family): the stable branch ends there (physics: the bridge becomes
// unstable to an asymmetric or Rayleigh-Plateau mode; for unequal spheres the
// same instability appears as the nearby fold). Bisection on sigma for the
// last point before the crossing.
bool ScaledStableBranch::end_at_branch_point(double dsigma) {
  const CurvePoint base = curve_.back();
  double sa = 0.0, sb = dsigma;
  CurvePoint last = base;
  for (int it = 0; it < 40 && sb - sa > 1e-9; ++it) {
    const double sc = 0.5 * (sa + sb);
    CurvePoint trial;
    if (point_along(base, sc, &trial) && trial.raw_sign == base.raw_sign && trial.slope > 0.0) {
      sa = sc;
      last = trial;
    } else {
      sb = sc;
    }
  }
  return finish_at_rupture(last);
}

// Marks `end` as the rupture point: D_max, the rupture coordinate w of every
// curve point, and the end point itself (w = 0).
bool ScaledStableBranch::finish_at_rupture(CurvePoint end) {
  rupture_ = end.bridge;
  const double dmax = rupture_.gap;
  if (!(dmax > 0.0)) return false;
  for (CurvePoint& p : curve_) p.w = std::sqrt(std::max(0.0, 1.0 - p.bridge.gap / dmax));
  curve_[0].w = 1.0;
  end.w = 0.0;
  if (distance(end, curve_.back()) > 0.0) curve_.push_back(end);
  else curve_.back().w = 0.0;
  return true;
}

ScaledBridge ScaledStableBranch::at_rupture_coordinate(double w, bool* ok) const {
  if (ok) *ok = valid_;
  if (!valid_) return ScaledBridge{};
  w = std::clamp(w, 0.0, 1.0);
  if (w >= 1.0) return contact_;
  // Within 1e-6 of rupture: the rupture bridge itself (P, F change by ~w).
  if (w <= 1e-6) return rupture_;
  // Segment with curve_[k].w >= w > curve_[k+1].w; the rupture point is last.
  std::size_t k = 0;
  while (k + 2 < curve_.size() && curve_[k + 1].w >= w) ++k;
  const CurvePoint& base = curve_[k];
  const CurvePoint& end = curve_[k + 1];
  if (end.w == w) return end.bridge;
  double tau = 0.0;
  const std::array<double, 3> g = hermite_guess(base, end, w, &tau);
  const Unknowns guess(g[0], g[1], g[2]);
  if (w > 1e-2) {
    // Newton on (V*, D*, g) is well conditioned away from rupture.
    const Scales s{Eigen::Vector3d(scale_[0], scale_[1], scale_[2]), std::cbrt(volume_)};
    const double gap = rupture_.gap * (1.0 - w * w);
    const ProfileEnd e = newton_solve(a_, theta_, volume_, gap_constraint(gap), s, guess, 8);
    if (e.valid) return e.bridge;
  }
  const double seg = distance(base, end);
  return secant_along(base, w, seg * tau, 1.5 * seg, ok);
}

// Initial guess between two curve points: cubic Hermite in sigma for w(sigma)
// and z(sigma), with dw/dsigma = -(dD/dsigma) / (2 w D_max), at the rupture
// end (w = 0) the segment's secant slope. *tau: the segment fraction.
std::array<double, 3> ScaledStableBranch::hermite_guess(const CurvePoint& base,
                                                       const CurvePoint& end, double w,
                                                       double* tau) const {
  const double dmax = rupture_.gap;
  const double seg = distance(base, end);
  const double wp0 = base.w > 0 ? -base.slope / (2.0 * base.w * dmax) : 0.0;
  const double wp1 = end.w > 0 ? -end.slope / (2.0 * end.w * dmax) : (end.w - base.w) / seg;
  double lo = 0.0, hi = 1.0;
  for (int it = 0; it < 50; ++it) {
    const double mid = 0.5 * (lo + hi);
    const HermiteBasis hb(mid);
    const double wm = hb.h00 * base.w + hb.h10 * seg * wp0 + hb.h01 * end.w + hb.h11 * seg * wp1;
    if (wm > w) lo = mid; else hi = mid;
  }
  *tau = 0.5 * (lo + hi);
  const HermiteBasis hb(*tau);
  std::array<double, 3> guess;
  for (int i = 0; i < 3; ++i)
    guess[i] = hb.h00 * base.z[i] + hb.h10 * seg * base.t[i] * scale_[i] + hb.h01 * end.z[i] +
               hb.h11 * seg * end.t[i] * scale_[i];
  return guess;
}

// Secant iteration on sigma for w(sigma) = w along the corrector from `base`
// (start at sigma1, sigma kept in [0, limit]); w is smooth and monotone in
// sigma, also at the fold.
ScaledBridge ScaledStableBranch::secant_along(const CurvePoint& base, double w, double sigma1,
                                              double limit, bool* ok) const {
  const double dmax = rupture_.gap;
  auto w_of = [dmax](const CurvePoint& p) {
    return std::sqrt(std::max(0.0, 1.0 - p.bridge.gap / dmax));
  };
  double s0 = 0.0, f0 = base.w - w, s1 = sigma1;
  CurvePoint best = base;
  double best_err = std::fabs(f0);
  for (int it = 0; it < 30; ++it) {
    CurvePoint trial;
    if (!point_along(base, s1, &trial)) {
      s1 = 0.5 * (s0 + s1);  // corrector failed: retreat towards the last point
      continue;
    }
    const double f1 = w_of(trial) - w;
    if (std::fabs(f1) < best_err) {
      best = trial;
      best_err = std::fabs(f1);
    }
    if (best_err < 1e-11 || f1 == f0) break;
    const double s2 = std::clamp(s1 - f1 * (s1 - s0) / (f1 - f0), 0.0, limit);
    s0 = s1;
    f0 = f1;
    s1 = s2;
  }
  if (ok && best_err > 1e-9) *ok = false;
  return best.bridge;
}

ScaledBridge ScaledStableBranch::at_gap(double gap, bool* ok) const {
  if (!valid_) {
    if (ok) *ok = false;
    return ScaledBridge{};
  }
  const double x = std::clamp(gap / rupture_.gap, 0.0, 1.0);
  return at_rupture_coordinate(std::sqrt(1.0 - x), ok);
}

// ---------------------------------------------------------------------------
// SI interface.

namespace {

struct Scaled {
  double a, R2;
  bool swapped;  // true if p.R1 is the larger sphere
};

Scaled scale_of(const BridgeParams& p) {
  const bool swapped = p.R1 > p.R2;
  const double R_small = swapped ? p.R2 : p.R1;
  const double R_large = swapped ? p.R1 : p.R2;
  return {R_small / R_large, R_large, swapped};
}

// Bisection in ln V on [lo, hi] for a sign change of f (f(lo) = f_lo).
template <class F>
double bisect_volume(F&& f, double lo, double hi, double f_lo) {
  bool exists = false;
  for (int it = 0; it < 50; ++it) {
    const double mid = 0.5 * (lo + hi);
    const double fm = f(mid, &exists);
    if (exists && (fm < 0.0) == (f_lo < 0.0)) {
      lo = mid;
      f_lo = fm;
    } else {
      hi = mid;
    }
  }
  return std::exp(0.5 * (lo + hi));
}

YoungLaplaceBridge to_si(const BridgeParams& p, const Scaled& sc, const ScaledBridge& b) {
  YoungLaplaceBridge out;
  out.exists = true;
  out.pressure = -b.suction * p.gamma / sc.R2;        // u* = -P R2 / gamma
  out.force = 2.0 * kPi * p.gamma * sc.R2 * b.force;  // F* = F / (2 pi gamma R2)
  out.filling_angle_1 = sc.swapped ? b.filling_angle_2 : b.filling_angle_1;
  out.filling_angle_2 = sc.swapped ? b.filling_angle_1 : b.filling_angle_2;
  out.neck_radius = b.neck_radius * sc.R2;
  return out;
}

}  // namespace

YoungLaplaceBridge solve_young_laplace(const BridgeParams& p, double volume,
                                       double separation) {
  const Scaled sc = scale_of(p);
  const ScaledStableBranch branch(sc.a, p.theta, volume / (sc.R2 * sc.R2 * sc.R2));
  if (!branch.valid()) return YoungLaplaceBridge{};
  const double gap = std::max(0.0, separation) / sc.R2;
  // s = s_max itself exists (the rupture point); allow its rounding.
  if (gap > branch.max_gap() * (1.0 + 1e-12)) return YoungLaplaceBridge{};
  bool ok = false;
  const ScaledBridge b = branch.at_gap(gap, &ok);
  if (!ok) return YoungLaplaceBridge{};
  return to_si(p, sc, b);
}

double young_laplace_max_separation(const BridgeParams& p, double volume) {
  const Scaled sc = scale_of(p);
  const ScaledStableBranch branch(sc.a, p.theta, volume / (sc.R2 * sc.R2 * sc.R2));
  return branch.valid() ? branch.max_gap() * sc.R2 : 0.0;
}

double young_laplace_volume(const BridgeParams& p, double pressure, double separation) {
  // Scan ln V down from V = 0.3 R^3 (R = effective radius) to 1e-6 R^3 for
  // the first sign change of P(V, s) - P among the existing bridges, then
  // bisect: the largest such volume, on the part of the stable branch that is
  // also stable under pressure control (suction falling with volume). Slow
  // (tens of direct solves); LaplaceTable::volume is the fast version.
  const double R = effective_radius(p.R1, p.R2);
  const double log_top = std::log(0.3 * R * R * R), log_bottom = std::log(1e-6 * R * R * R);
  auto excess = [&](double log_V, bool* exists) {
    const YoungLaplaceBridge b = solve_young_laplace(p, std::exp(log_V), separation);
    *exists = b.exists;
    return b.pressure - pressure;
  };
  constexpr int kScan = 40;
  bool exists = false;
  double hi = log_top, f_hi = excess(hi, &exists);
  if (!exists) return 0.0;
  for (int n = 1; n <= kScan; ++n) {
    const double lo = log_top - (log_top - log_bottom) * n / kScan;
    const double f_lo = excess(lo, &exists);
    if (!exists) {
      // Below the smallest volume that exists at this gap: refine the end.
      double a = lo, b = hi;
      for (int it = 0; it < 40; ++it) {
        const double mid = 0.5 * (a + b);
        excess(mid, &exists);
        if (exists) b = mid; else a = mid;
      }
      const double f_end = excess(b, &exists);
      if ((f_end < 0.0) == (f_hi < 0.0)) return 0.0;
      return bisect_volume(excess, b, hi, f_end);
    }
    if ((f_lo < 0.0) != (f_hi < 0.0) || f_lo == 0.0) return bisect_volume(excess, lo, hi, f_lo);
    hi = lo;
    f_hi = f_lo;
  }
  return 0.0;
}

}  // namespace capillary
