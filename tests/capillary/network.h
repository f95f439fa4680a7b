// Hand-built contact networks for the tests of the migration stages: a few
// grains at given positions, bridges with given volumes, a bridge law simple
// enough to work the expected numbers out by hand, and an exchange that
// copies owned grains' rows to their ghost copies within one process.
#pragma once

#include <array>
#include <cmath>
#include <memory>
#include <utility>
#include <vector>

#include "capillary/contact_network.h"

namespace testnet {

/// P = -a / V (the suction falls as the bridge grows), s_c constant,
/// M1: V(P) = -a / P at any gap (dV/dP = a / P^2).
class SimpleLaw : public capillary::BridgeLaw {
 public:
  SimpleLaw(double gamma, double a, double s_c) : gamma_(gamma), a_(a), s_c_(s_c) {}
  double surface_tension() const override { return gamma_; }
  double rupture_distance(const capillary::Contact&, double) const override { return s_c_; }
  double laplace_pressure(const capillary::Contact&, double volume) const override {
    return -a_ / volume;
  }
  double volume_at_pressure(const capillary::Contact&, double pressure, double* dvdp,
                            capillary::LaplaceTable::VolumeScan*) const override {
    if (dvdp) *dvdp = a_ / (pressure * pressure);
    return -a_ / pressure;
  }

 private:
  double gamma_, a_, s_c_;
};

/// Copies each ghost's row from the owned grain it is a copy of (one
/// process standing in for the ranks), and counts the calls.
class MirrorExchange : public capillary::Exchange {
 public:
  std::vector<std::pair<int, int>> ghost_of;  // (ghost index, owned index)
  int forwards = 0, sums = 0;
  void forward(double* rows, int stride, const std::vector<int>&) override {
    ++forwards;
    for (const auto& go : ghost_of)
      for (int e = 0; e < stride; ++e) rows[go.first * stride + e] = rows[go.second * stride + e];
  }
  /// As LiggghtsExchange: the values of a row in use, zeros beyond them.
  void forward_rows(double* rows, int stride, RowLength length,
                    const std::vector<int>&) override {
    ++forwards;
    for (const auto& go : ghost_of) {
      const int n = length(&rows[go.second * stride], stride);
      for (int e = 0; e < stride; ++e)
        rows[go.first * stride + e] = e < n ? rows[go.second * stride + e] : 0.0;
    }
  }
  void sum(double*, int) override { ++sums; }
  void max(double*, int) override {}
};

/// Grains at positions x (all radius R), the first n_owned owned.
struct Network {
  double R;
  std::vector<std::array<double, 3>> x;
  std::vector<double> radius, film;
  std::vector<int> mask;
  int n_owned;
  // Volumes live here (stable addresses: reserve before adding).
  std::vector<std::unique_ptr<double>> volumes;
  std::vector<capillary::Contact> contacts;

  Network(double R_, std::vector<std::array<double, 3>> x_, int n_owned_ = -1)
      : R(R_), x(std::move(x_)), radius(x.size(), R_), film(x.size(), 0.0), mask(x.size(), 1),
        n_owned(n_owned_ < 0 ? static_cast<int>(x.size()) : n_owned_) {}

  /// A pair (i owned, j) with bridge volume V (0: touching or dry).
  double* add(int i, int j, double V) {
    volumes.emplace_back(new double(V));
    const double d[3] = {x[i][0] - x[j][0], x[i][1] - x[j][1], x[i][2] - x[j][2]};
    const double rsq = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
    contacts.emplace_back(i, j, j < n_owned, volumes.back().get(), d, rsq, radius[i] + radius[j]);
    return volumes.back().get();
  }
  capillary::Grains grains() {
    capillary::Grains g;
    g.n_owned = n_owned;
    g.n_all = static_cast<int>(x.size());
    g.radius = radius.data();
    g.mask = mask.data();
    g.groupbit = 1;
    g.film = film.data();
    return g;
  }
  /// All liquid, each bridge copy counted by its ends() share.
  double total() const {
    double t = 0.0;
    for (const auto& c : contacts) t += *c.volume * c.ends();
    for (int g = 0; g < n_owned; ++g) t += film[g];
    return t;
  }
};

/// A point at distance r from `centre` along the unit vector u.
inline std::array<double, 3> at(const std::array<double, 3>& centre, const std::array<double, 3>& u,
                                double r) {
  const double n = std::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
  return {centre[0] + r * u[0] / n, centre[1] + r * u[1] / n, centre[2] + r * u[2] / n};
}

}  // namespace testnet
