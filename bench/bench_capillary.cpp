// Per-contact cost of the single-bridge calls (issue targets on the reference
// machine: LaplaceTable pressure lookup < 50 ns, Willett force < 40 ns).
// Inputs are random with a fixed seed, drawn before timing, in the range of
// the paper's simulations (radii 0.775..0.925 mm, gamma 0.05 N/m, V* = V/R^3
// in [1e-3, 5e-2], gaps up to 0.9 of Lian's rupture distance); each benchmark
// cycles through them so branch prediction and caches see realistic variety.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstddef>
#include <filesystem>
#include <string>
#include <random>
#include <vector>

#include "capillary/bridge.h"
#include "capillary/capillary_force.h"
#include "capillary/laplace_table.h"
#include "capillary/rupture.h"
#include "capillary/willett.h"
#include "liquid_bridge_contact.h"
#include "../tests/capillary/scanned_volume.h"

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

// The timed loop of every per-contact benchmark: `call` on the inputs in turn.
template <typename Input, typename Call>
void time_over(benchmark::State& state, const std::vector<Input>& inputs, Call&& call) {
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(call(inputs[i++ & (kContacts - 1)]));
}

const capillary::LaplaceTable& bench_table() {
  return capillary::LaplaceTable::for_contact_angle(capillary::degrees_to_radians(kThetaDeg));
}

// Baseline for ratios on a noisy shared machine: one exp and one log on the
// same inputs (the Willett fit needs two of each).
void BM_BaselineExpLog(benchmark::State& state) {
  time_over(state, contacts(), [&](const Contact& c) {
    return std::exp(c.separation * 1e3) + std::log(c.volume);
  });
}
BENCHMARK(BM_BaselineExpLog);

void BM_WillettForce(benchmark::State& state) {
  time_over(state, contacts(), [&](const Contact& c) {
    return capillary::willett_force(c.params, c.volume, c.separation);
  });
}
BENCHMARK(BM_WillettForce);

// The per-material-pair fit object, built once (what the LIGGGHTS model can do).
void BM_WillettFitForce(benchmark::State& state) {
  const capillary::WillettFit fit(capillary::degrees_to_radians(kThetaDeg));
  time_over(state, contacts(), [&](const Contact& c) {
    return fit.force(capillary::effective_radius(c.params.R1, c.params.R2), c.params.gamma, c.volume,
                     c.separation);
  });
}
BENCHMARK(BM_WillettFitForce);

void BM_WillettSimpleForce(benchmark::State& state) {
  time_over(state, contacts(), [&](const Contact& c) {
    return capillary::willett_simple_force(c.params, c.volume, c.separation);
  });
}
BENCHMARK(BM_WillettSimpleForce);

void BM_LianRuptureDistance(benchmark::State& state) {
  time_over(state, contacts(), [&](const Contact& c) {
    return capillary::rupture_distance(capillary::RuptureLaw::Lian, c.params, c.volume);
  });
}
BENCHMARK(BM_LianRuptureDistance);

void BM_LaplaceTablePressure(benchmark::State& state) {
  const auto& table = bench_table();
  time_over(state, laplace_contacts(), [&](const Contact& c) {
    return table.pressure(c.params, c.volume, c.separation);
  });
}
BENCHMARK(BM_LaplaceTablePressure);

void BM_LaplaceTableForce(benchmark::State& state) {
  const auto& table = bench_table();
  time_over(state, laplace_contacts(), [&](const Contact& c) {
    return table.force(c.params, c.volume, c.separation);
  });
}
BENCHMARK(BM_LaplaceTableForce);

// M1's inverse lookup: the volume with a given pressure at a given gap, with
// dV/dP (pressures of random bridges of the table's range, perturbed by 1 %).
struct PressureTarget {
  capillary::BridgeParams params;
  double pressure;
  double separation;
};
const std::vector<PressureTarget>& pressure_targets() {
  static const std::vector<PressureTarget> list = [] {
    const auto& table = bench_table();
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> jitter(-0.01, 0.01);
    std::vector<PressureTarget> out;
    for (const Contact& c : laplace_contacts())
      out.push_back({c.params, table.pressure(c.params, c.volume, c.separation) * (1.0 + jitter(rng)),
                     c.separation});
    return out;
  }();
  return list;
}

void BM_LaplaceTableVolume(benchmark::State& state) {
  const auto& table = bench_table();
  time_over(state, pressure_targets(), [&](const PressureTarget& c) {
    double dVdP = 0.0;
    const double V = table.volume(c.params, c.pressure, c.separation, &dVdP);
    benchmark::DoNotOptimize(dVdP);
    return V;
  });
}
BENCHMARK(BM_LaplaceTableVolume);

// The search volume() replaced (scan of ln V, bisection; on the public
// lookups, tests/capillary/scanned_volume.h): the "before" of
// bench/TABLE_LEVERS.md, measured in the same invocation.
void BM_LaplaceTableVolumeScan(benchmark::State& state) {
  const auto& table = bench_table();
  time_over(state, pressure_targets(), [&](const PressureTarget& c) {
    return capillary::scanned_volume(table, c.params, c.pressure, c.separation);
  });
}
BENCHMARK(BM_LaplaceTableVolumeScan);

// The pair loop's call per separated bridge, LiquidBridgeContact::force (one
// atom type; Lian's rupture law), against the body it replaced: params(),
// the cube root of s_c, and capillary_force's dispatch (for the laplace law
// with the table's lookup by contact angle).
liquid::LiquidBridgeContact make_contact(capillary::ForceLaw law) {
  liquid::LiquidBridgeContact contact;
  contact.set_laws(law, capillary::RuptureLaw::Lian);
  const double angles[2] = {0.0, capillary::degrees_to_radians(kThetaDeg)};
  contact.configure(0.05, angles, 1);
  return contact;
}

double previous_contact_force(const liquid::LiquidBridgeContact& contact, const Contact& c) {
  const capillary::BridgeParams p = contact.params(1, 1, c.params.R1, c.params.R2);
  if (c.separation <= 0.0)
    return capillary::capillary_force(contact.force_law(), p, c.volume, 0.0, HUGE_VAL);
  const double s_c = capillary::rupture_distance(contact.rupture_law(), p, c.volume);
  return capillary::capillary_force(contact.force_law(), p, c.volume, c.separation, s_c);
}

template <capillary::ForceLaw law, bool previous>
void BM_ContactForce(benchmark::State& state) {
  const liquid::LiquidBridgeContact contact = make_contact(law);
  time_over(state, law == capillary::ForceLaw::Laplace ? laplace_contacts() : contacts(),
            [&](const Contact& c) {
              return previous ? previous_contact_force(contact, c)
                              : contact.force(1, 1, c.params.R1, c.params.R2, c.volume, c.separation);
            });
}
BENCHMARK(BM_ContactForce<capillary::ForceLaw::Willett, true>)->Name("BM_ContactForceWillettBefore");
BENCHMARK(BM_ContactForce<capillary::ForceLaw::Willett, false>)->Name("BM_ContactForceWillett");
BENCHMARK(BM_ContactForce<capillary::ForceLaw::Laplace, true>)->Name("BM_ContactForceLaplaceBefore");
BENCHMARK(BM_ContactForce<capillary::ForceLaw::Laplace, false>)->Name("BM_ContactForceLaplace");

// First use of a new contact angle: the build of the two radius-ratio nodes
// a near-monodisperse pair needs (target: well under 2 s per node; this was
// a wall-clock assertion in tests/capillary/test_laplace_table.cpp). Each
// iteration uses a fresh table, not the shared cache.
void BM_LaplaceTableNodeBuild(benchmark::State& state) {
  const double theta = capillary::degrees_to_radians(12.5);
  const capillary::BridgeParams p{1e-3, 1.001e-3, theta, 0.05};
  for (auto _ : state) {
    capillary::LaplaceTable table(theta, "");  // (no on-disk cache)
    benchmark::DoNotOptimize(table.pressure(p, 1e-12, 1e-6));
    if (table.built_nodes() != 2) state.SkipWithError("expected two ratio nodes");
  }
}
BENCHMARK(BM_LaplaceTableNodeBuild)->Unit(benchmark::kMillisecond)->Iterations(3);

// The same two nodes read from the on-disk cache (a directory of its own
// under the system's temporary directory, filled before timing).
void BM_LaplaceTableNodeLoad(benchmark::State& state) {
  const double theta = capillary::degrees_to_radians(12.5);
  const capillary::BridgeParams p{1e-3, 1.001e-3, theta, 0.05};
  const std::string dir =
      (std::filesystem::temp_directory_path() / "liquid-table-bench-cache").string();
  capillary::LaplaceTable(theta, dir).pressure(p, 1e-12, 1e-6);  // fills the cache
  for (auto _ : state) {
    capillary::LaplaceTable table(theta, dir);
    benchmark::DoNotOptimize(table.pressure(p, 1e-12, 1e-6));
    if (table.loaded_nodes() != 2) state.SkipWithError("expected two nodes from the cache");
  }
  std::error_code ec;
  std::filesystem::remove_all(dir, ec);
}
BENCHMARK(BM_LaplaceTableNodeLoad)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
