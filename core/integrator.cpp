#include "integrator.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>

#include "streaming_pass.hpp"

namespace molten {

const char* to_string(Scheme s) {
  return s == Scheme::velocity_verlet ? "velocity_verlet" : "symplectic_euler";
}

namespace {

// 0 * v is +-0 for a finite v and NaN for an infinite or NaN one, so the sum of
// these terms over the particles is NaN where any checked value may be
// non-finite: a streaming reduction that vectorises, run every step.
inline double probe_term(double x, double y, double z, double vx, double vy, double vz, double fx, double fy,
                         double fz, double psi, double rate) {
  return 0.0 * (x + y + z + vx + vy + vz + fx + fy + fz + psi + rate);
}

struct KickResult {
  double v2_max = 0.0;  // the largest |v|^2 of the drift (0 without)
  double probe = 0.0;   // the sum of probe_term over the particles after the kick (0 without)
};

// v += dt_kick (F/m + g - drag v); then, with Drift, x += dt_drift v; with
// Probe, the non-finite probe of every column first_non_finite checks.
template <bool Drift, bool Probe>
KickResult kick_impl(ParticleStore& s, double dt_kick, double dt_drift, const BodyForces& body) {
  const std::size_t n = s.size();
  double *x = s.x.data(), *y = s.y.data(), *z = s.z.data();
  double *vx = s.vx.data(), *vy = s.vy.data(), *vz = s.vz.data();
  const double *fx = s.fx.data(), *fy = s.fy.data(), *fz = s.fz.data(), *m = s.mass.data();
  const double *psi = s.psi.data(), *rate = s.heat_rate.data();
  const double gx = dt_kick * body.gravity[0], gy = dt_kick * body.gravity[1], gz = dt_kick * body.gravity[2];
  const double keep = 1.0 - dt_kick * body.drag;
  double v2_max = 0.0, probe = 0.0;
#pragma omp parallel for simd schedule(static) reduction(max : v2_max) reduction(+ : probe) \
    if(parallel : streams_in_parallel(n))
  for (std::size_t i = 0; i < n; ++i) {
    const double a = dt_kick / m[i];
    vx[i] = keep * vx[i] + a * fx[i] + gx;
    vy[i] = keep * vy[i] + a * fy[i] + gy;
    vz[i] = keep * vz[i] + a * fz[i] + gz;
    if constexpr (Drift) {
      x[i] += dt_drift * vx[i];
      y[i] += dt_drift * vy[i];
      z[i] += dt_drift * vz[i];
      v2_max = std::max(v2_max, vx[i] * vx[i] + vy[i] * vy[i] + vz[i] * vz[i]);
    }
    if constexpr (Probe) {
      probe += probe_term(x[i], y[i], z[i], vx[i], vy[i], vz[i], fx[i], fy[i], fz[i], psi[i], rate[i]);
    }
  }
  return {v2_max, probe};
}

}  // namespace

bool kick_and_probe(ParticleStore& s, double dt, const BodyForces& body) {
  return std::isnan(kick_impl<false, true>(s, dt, 0.0, body).probe);
}

double kick_drift(ParticleStore& s, double dt_kick, double dt_drift, const BodyForces& body) {
  return kick_impl<true, false>(s, dt_kick, dt_drift, body).v2_max;
}

void heat_euler(ParticleStore& s, double dt) {
  const std::size_t n = s.size();
  double* psi = s.psi.data();
  const double* rate = s.heat_rate.data();
#pragma omp parallel for simd schedule(static) if(parallel : streams_in_parallel(n))
  for (std::size_t i = 0; i < n; ++i) psi[i] += dt * rate[i];
}

std::size_t heat_euler_and_check(ParticleStore& s, double dt, const double* limit) {
  const std::size_t n = s.size();
  double* psi = s.psi.data();
  const double* rate = s.heat_rate.data();
  const std::int32_t* material = s.material.data();
  std::size_t first = n;
#pragma omp parallel for simd schedule(static) reduction(min : first) if(parallel : streams_in_parallel(n))
  for (std::size_t i = 0; i < n; ++i) {
    psi[i] += dt * rate[i];
    first = psi[i] >= limit[material[i]] && i < first ? i : first;
  }
  return first;
}

std::optional<NonFinite> first_non_finite(const ParticleStore& s) {
  const std::size_t n = s.size();
  // The probe first; the search below runs only after a hit (or where the
  // finite values' sum overflowed, and then finds none).
  const double *x = s.x.data(), *y = s.y.data(), *z = s.z.data(), *vx = s.vx.data(), *vy = s.vy.data(),
               *vz = s.vz.data(), *fx = s.fx.data(), *fy = s.fy.data(), *fz = s.fz.data(), *psi = s.psi.data(),
               *rate = s.heat_rate.data();
  double probe = 0.0;
#pragma omp parallel for simd schedule(static) reduction(+ : probe) if(parallel : streams_in_parallel(n))
  for (std::size_t i = 0; i < n; ++i) {
    probe += probe_term(x[i], y[i], z[i], vx[i], vy[i], vz[i], fx[i], fy[i], fz[i], psi[i], rate[i]);
  }
  if (!std::isnan(probe)) return std::nullopt;
  const double* columns[] = {x, y, z, vx, vy, vz, fx, fy, fz, psi, rate};
  const char* names[] = {"position x", "position y", "position z", "velocity x", "velocity y", "velocity z",
                         "force x",    "force y",    "force z",    "psi",        "heat rate"};
  std::size_t first = std::numeric_limits<std::size_t>::max();
#pragma omp parallel for schedule(static) reduction(min : first)
  for (std::size_t i = 0; i < n; ++i) {
    bool finite = true;
    for (const double* c : columns) finite = finite && std::isfinite(c[i]);
    if (!finite && i < first) first = i;
  }
  if (first == std::numeric_limits<std::size_t>::max()) return std::nullopt;
  for (std::size_t q = 0; q < std::size(columns); ++q) {
    if (!std::isfinite(columns[q][first])) return NonFinite{first, s.id[first], names[q], columns[q][first]};
  }
  return std::nullopt;
}

}  // namespace molten
