// Per-contact cost of the single-bridge calls (issue targets on the reference
// machine: LaplaceTable pressure lookup < 50 ns, Willett force < 40 ns).
// Inputs are random with a fixed seed, drawn before timing, in the range of
// the paper's simulations (radii 0.775..0.925 mm, gamma 0.05 N/m, V* = V/R^3
// in [1e-3, 5e-2], gaps up to 0.9 of Lian's rupture distance); each benchmark
// cycles through them so branch prediction and caches see realistic variety.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstddef>
#include <random>
#include <vector>

#include "capillary/bridge.h"
#include "capillary/laplace_table.h"
#include "capillary/rupture.h"
#include "capillary/willett.h"

namespace {

struct Contact {
  capillary::BridgeParams params;
  double volume;
  double separation;
};

constexpr std::size_t kContacts = 4096;  // power of two: cheap wrap-around
constexpr double kThetaDeg = 20.0;       // one material pair, one table

// The same radii and volumes for every benchmark; the gap is a random fraction
// (up to 0.9) of Lian's rupture distance, or for the table lookups of the
// largest gap with a Young-Laplace solution (the table's range).
std::vector<Contact> make_contacts(bool within_young_laplace) {
  std::mt19937_64 rng(20120613);
  std::uniform_real_distribution<double> radius(0.775e-3, 0.925e-3);
  std::uniform_real_distribution<double> log_vstar(std::log(1e-3), std::log(5e-2));
  std::uniform_real_distribution<double> gap_fraction(0.0, 0.9);
  const double theta = capillary::degrees_to_radians(kThetaDeg);
  const auto* table =
      within_young_laplace ? &capillary::LaplaceTable::for_contact_angle(theta) : nullptr;
  std::vector<Contact> out;
  out.reserve(kContacts);
  for (std::size_t i = 0; i < kContacts; ++i) {
    Contact c;
    c.params = {radius(rng), radius(rng), theta, 0.05};
    const double R = capillary::effective_radius(c.params.R1, c.params.R2);
    c.volume = std::exp(log_vstar(rng)) * R * R * R;
    const double max_gap = table ? table->max_separation(c.params, c.volume)
                                 : capillary::lian_rupture_distance(theta, c.volume);
    c.separation = gap_fraction(rng) * max_gap;
    out.push_back(c);
  }
  return out;
}

const std::vector<Contact>& contacts() {
  static const std::vector<Contact> list = make_contacts(false);
  return list;
}

const std::vector<Contact>& laplace_contacts() {
  static const std::vector<Contact> list = make_contacts(true);
  return list;
}

// Baseline for ratios on a noisy shared machine: one exp and one log on the
// same inputs (the Willett fit needs two of each).
void BM_BaselineExpLog(benchmark::State& state) {
  const auto& cs = contacts();
  std::size_t i = 0;
  for (auto _ : state) {
    const Contact& c = cs[i++ & (kContacts - 1)];
    benchmark::DoNotOptimize(std::exp(c.separation * 1e3) + std::log(c.volume));
  }
}
BENCHMARK(BM_BaselineExpLog);

void BM_WillettForce(benchmark::State& state) {
  const auto& cs = contacts();
  std::size_t i = 0;
  for (auto _ : state) {
    const Contact& c = cs[i++ & (kContacts - 1)];
    benchmark::DoNotOptimize(capillary::willett_force(c.params, c.volume, c.separation));
  }
}
BENCHMARK(BM_WillettForce);

// The per-material-pair fit object, built once (what the LIGGGHTS model can do).
void BM_WillettFitForce(benchmark::State& state) {
  const auto& cs = contacts();
  const capillary::WillettFit fit(capillary::degrees_to_radians(kThetaDeg));
  std::size_t i = 0;
  for (auto _ : state) {
    const Contact& c = cs[i++ & (kContacts - 1)];
    const double R = capillary::effective_radius(c.params.R1, c.params.R2);
    benchmark::DoNotOptimize(fit.force(R, c.params.gamma, c.volume, c.separation));
  }
}
BENCHMARK(BM_WillettFitForce);

void BM_WillettSimpleForce(benchmark::State& state) {
  const auto& cs = contacts();
  std::size_t i = 0;
  for (auto _ : state) {
    const Contact& c = cs[i++ & (kContacts - 1)];
    benchmark::DoNotOptimize(
        capillary::willett_simple_force(c.params, c.volume, c.separation));
  }
}
BENCHMARK(BM_WillettSimpleForce);

void BM_LianRuptureDistance(benchmark::State& state) {
  const auto& cs = contacts();
  std::size_t i = 0;
  for (auto _ : state) {
    const Contact& c = cs[i++ & (kContacts - 1)];
    benchmark::DoNotOptimize(capillary::rupture_distance(capillary::RuptureLaw::Lian,
                                                         c.params, c.volume));
  }
}
BENCHMARK(BM_LianRuptureDistance);

void BM_LaplaceTablePressure(benchmark::State& state) {
  const auto& cs = laplace_contacts();
  const auto& table =
      capillary::LaplaceTable::for_contact_angle(capillary::degrees_to_radians(kThetaDeg));
  std::size_t i = 0;
  for (auto _ : state) {
    const Contact& c = cs[i++ & (kContacts - 1)];
    benchmark::DoNotOptimize(table.pressure(c.params, c.volume, c.separation));
  }
}
BENCHMARK(BM_LaplaceTablePressure);

void BM_LaplaceTableForce(benchmark::State& state) {
  const auto& cs = laplace_contacts();
  const auto& table =
      capillary::LaplaceTable::for_contact_angle(capillary::degrees_to_radians(kThetaDeg));
  std::size_t i = 0;
  for (auto _ : state) {
    const Contact& c = cs[i++ & (kContacts - 1)];
    benchmark::DoNotOptimize(table.force(c.params, c.volume, c.separation));
  }
}
BENCHMARK(BM_LaplaceTableForce);

// First use of a new contact angle: the build of the two radius-ratio nodes
// a near-monodisperse pair needs (target: well under 2 s per node; this was
// a wall-clock assertion in tests/capillary/test_laplace_table.cpp). Each
// iteration uses a fresh table, not the shared cache.
void BM_LaplaceTableNodeBuild(benchmark::State& state) {
  const double theta = capillary::degrees_to_radians(12.5);
  const capillary::BridgeParams p{1e-3, 1.001e-3, theta, 0.05};
  for (auto _ : state) {
    capillary::LaplaceTable table(theta);
    benchmark::DoNotOptimize(table.pressure(p, 1e-12, 1e-6));
    if (table.built_nodes() != 2) state.SkipWithError("expected two ratio nodes");
  }
}
BENCHMARK(BM_LaplaceTableNodeBuild)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
