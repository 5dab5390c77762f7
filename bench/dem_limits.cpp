// What this machine can do at best for the work of a DEM step: the two floors against which the
// particle-steps per second of bench/dem_throughput and bench/full-case are read
// (results/bench/limit_estimate_*.md puts them together with the bytes and contacts of a step).
//
//   memory  STREAM-style copy (a = b) and triad (a = b + s c) for each thread count, over arrays
//           of about a settled bed's working set and over arrays far larger than the caches: the
//           bandwidth that bounds the loops streaming the per-sphere and per-pair arrays. Bytes
//           are counted as the program reads and writes them (16 B per copy element, 24 B per
//           triad element), without the read of each stored line that the cache does first, as
//           STREAM counts them.
//   law     the Hertz-Mindlin law with its tangential history and the type A rolling torque, the
//           library's own inline functions (silo/dem/contact/), on a set of contacts that stays
//           in the L1 and L2 caches: the arithmetic floor of one contact, ns per contact, on one
//           thread. A quarter of the contacts slide (the Coulomb branch), as in a discharging bed.
//
// It prints a table and one `result:` line per measurement. A benchmark, not a test: it never
// fails on a figure. Nothing else should run on the machine meanwhile.
#include "silo/dem/contact/hertz_mindlin.hpp"
#include "silo/dem/contact/rolling_resistance.hpp"
#include "silo/dem/materials.hpp"
#include "silo/dem/random.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <iostream>
#include <string>
#include <vector>

namespace {

namespace dem = silo::dem;
using dem::Vec3;

double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

struct Bandwidth {
  double copy_GB_s = 0.0;
  double triad_GB_s = 0.0;
};

/// Best of `repeats` passes (the first touches the pages, the best is the machine's, as STREAM).
Bandwidth measure_bandwidth(std::size_t n, int threads, int repeats) {
  std::vector<double> a(n), b(n), c(n);
  const auto ni = static_cast<std::int64_t>(n);
  // First touch by the same static split as the timed loops.
#pragma omp parallel for schedule(static) num_threads(threads)
  for (std::int64_t i = 0; i < ni; ++i) {
    a[i] = 0.0;
    b[i] = 1.0 + 1e-9 * static_cast<double>(i);
    c[i] = 2.0;
  }
  double best_copy = 1e300, best_triad = 1e300;
  const double s = 0.5;
  for (int r = 0; r < repeats; ++r) {
    double t0 = now_s();
#pragma omp parallel for schedule(static) num_threads(threads)
    for (std::int64_t i = 0; i < ni; ++i) a[i] = b[i];
    best_copy = std::min(best_copy, now_s() - t0);
    t0 = now_s();
#pragma omp parallel for schedule(static) num_threads(threads)
    for (std::int64_t i = 0; i < ni; ++i) a[i] = b[i] + s * c[i];
    best_triad = std::min(best_triad, now_s() - t0);
  }
  // Keep the stores observable.
  volatile double sink = a[n / 2];
  (void)sink;
  const double bytes = static_cast<double>(n) * sizeof(double);
  return {2.0 * bytes / best_copy * 1e-9, 3.0 * bytes / best_triad * 1e-9};
}

struct LawCost {
  double ns_per_contact = 0.0;
  double sliding_fraction = 0.0;
};

/// The contact laws on `n` contacts, `sweeps` times over, on one thread.
LawCost measure_law(std::size_t n, int sweeps) {
  // The 12 % bean against the 12 % bean of the reference case (E reduced to 5e7 Pa).
  dem::MaterialProperties bean;
  bean.density_kg_m3 = 1200.0;
  bean.youngs_modulus_Pa = 5e7;
  bean.poisson_ratio = 0.138;
  const dem::PairCoefficients coeff = dem::make_pair_coefficients(bean, bean, {0.367, 0.3, 0.05});
  const double dt = 2e-5, radius = 3.94e-3, mass = 1200.0 * 4.0 / 3.0 * M_PI * std::pow(radius, 3);

  dem::RandomStream rng(12345, 0);
  std::vector<dem::ContactKinematics> kin(n);
  std::vector<dem::ContactHistory> history(n);
  for (std::size_t i = 0; i < n; ++i) {
    dem::ContactKinematics& k = kin[i];
    Vec3 normal(rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0));
    k.normal = normal.normalized();
    k.overlap_m = radius * rng.uniform(1e-3, 1e-2);
    // Every fourth contact slips fast enough to sit on the Coulomb cap; the others barely move.
    const double speed = (i % 4 == 0) ? 0.2 : 1e-4;
    k.relative_velocity =
        speed * Vec3(rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0));
    k.relative_angular_velocity =
        Vec3(rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0));
    k.effective_radius_m = 0.5 * radius;
    k.effective_mass_kg = 0.5 * mass;
    k.rolling_inertia_kg_m2 = 0.5 * 1.4 * mass * radius * radius;
  }
  // The springs of the slow contacts grow by v_t dt every sweep; they are reset every 50 sweeps
  // (untimed), before they reach the cap, so that the mix of sticking and sliding stays the one set
  // above instead of every contact ending on the cap.
  constexpr int block = 50;
  const std::vector<dem::ContactHistory> fresh = history;
  Vec3 sum = Vec3::Zero();
  double elapsed = 0.0, sliding = 0.0;
  int blocks = 0;
  for (int done = 0; done < sweeps; done += block, ++blocks) {
    history = fresh;
    const double t0 = now_s();
    for (int sweep = 0; sweep < block; ++sweep) {
      for (std::size_t i = 0; i < n; ++i) {
        double normal_stiffness = 0.0;
        const dem::ContactResult r =
            dem::HertzMindlin::force(kin[i], coeff, history[i], dt, normal_stiffness);
        const Vec3 rolling = dem::RollingConstantTorque::torque(
            kin[i], coeff.rolling_friction, r.normal_force_N, normal_stiffness, history[i], dt, 0.0);
        sum += r.force + rolling;
      }
    }
    elapsed += now_s() - t0;
    // Which contacts sit on the cap at the end of the block (the spring then holds exactly the
    // capped force).
    for (std::size_t i = 0; i < n; ++i) {
      double normal_stiffness = 0.0;
      dem::ContactHistory h = history[i];
      const dem::ContactResult r = dem::HertzMindlin::force(kin[i], coeff, h, dt, normal_stiffness);
      const double tangential = (r.force - r.normal_force_N * kin[i].normal).norm();
      if (tangential >= coeff.friction * r.normal_force_N * (1.0 - 1e-9)) sliding += 1.0;
    }
  }
  const double swept = static_cast<double>(blocks) * block;
  volatile double sink = sum.x() + sum.y() + sum.z();
  (void)sink;
  return {elapsed / (static_cast<double>(n) * swept) * 1e9, sliding / (static_cast<double>(n) * blocks)};
}

void usage() {
  std::cout << "usage: dem_limits [--threads 1,2] [--quick]\n"
               "  --threads LIST  thread counts of the bandwidth measurement (default: 1 and all cores)\n"
               "  --quick         smaller arrays and fewer sweeps (a smoke run, not a measurement)\n";
}

}  // namespace

int main(int argc, char** argv) {
  try {
    std::vector<int> threads;
    bool quick = false;
    for (int i = 1; i < argc; ++i) {
      const std::string arg = argv[i];
      if (arg == "--quick") {
        quick = true;
      } else if (arg == "--threads" && i + 1 < argc) {
        const std::string list = argv[++i];
        std::size_t pos = 0;
        while (pos <= list.size()) {
          const std::size_t comma = std::min(list.find(',', pos), list.size());
          const int t = std::atoi(list.substr(pos, comma - pos).c_str());
          if (t < 1) throw std::runtime_error("--threads: '" + list + "' is not a list of counts >= 1");
          threads.push_back(t);
          pos = comma + 1;
        }
      } else if (arg == "-h" || arg == "--help") {
        usage();
        return 0;
      } else {
        usage();
        std::cerr << "dem_limits: unknown argument '" << arg << "'\n";
        return 2;
      }
    }
    if (threads.empty()) {
      threads.push_back(1);
      if (omp_get_num_procs() > 1) threads.push_back(omp_get_num_procs());
    }

    // Two sizes: 3 arrays of 8 MiB, about the working set of a 20,000-sphere bed (its per-sphere
    // and per-pair arrays, 20-25 MB), which a large last-level cache may hold; and 3 of 128 MiB,
    // far beyond any cache of this class of machine (main memory).
    const std::vector<std::size_t> sizes =
        quick ? std::vector<std::size_t>{std::size_t{1} << 16, std::size_t{1} << 20}
              : std::vector<std::size_t>{std::size_t{1} << 20, std::size_t{1} << 24};
    const int repeats = quick ? 2 : 10;
    std::printf("memory bandwidth, best of %d passes\n", repeats);
    std::printf("%12s %8s %14s %14s\n", "MiB/array", "threads", "copy GB/s", "triad GB/s");
    struct Row {
      std::size_t n;
      int threads;
      Bandwidth bw;
    };
    std::vector<Row> rows;
    for (std::size_t n : sizes) {
      for (int t : threads) {
        rows.push_back({n, t, measure_bandwidth(n, t, repeats)});
        std::printf("%12.1f %8d %14.2f %14.2f\n", static_cast<double>(n) * 8.0 / (1 << 20), t,
                    rows.back().bw.copy_GB_s, rows.back().bw.triad_GB_s);
      }
    }
    // 2,048 contacts: 2048 x (kinematics 128 B + history 48 B) = 352 KiB, in L2.
    const std::size_t contacts = 2048;
    const int sweeps = quick ? 200 : 20000;
    const LawCost law = measure_law(contacts, sweeps);
    std::printf(
        "\ncontact law (Hertz-Mindlin with history + type A rolling), %zu contacts in cache, %d sweeps, 1 "
        "thread\n  %.2f ns per contact, %.0f %% of them sliding\n",
        contacts, sweeps, law.ns_per_contact, 100.0 * law.sliding_fraction);
    for (const Row& row : rows) {
      std::printf("result: measure=memory threads=%d array_doubles=%zu copy_GB_s=%.3f triad_GB_s=%.3f\n",
                  row.threads, row.n, row.bw.copy_GB_s, row.bw.triad_GB_s);
    }
    std::printf(
        "result: measure=law threads=1 ns_per_contact=%.3f sliding_fraction=%.3f contacts=%zu sweeps=%d\n",
        law.ns_per_contact, law.sliding_fraction, contacts, sweeps);
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "dem_limits: " << e.what() << "\n";
    return 1;
  }
}
