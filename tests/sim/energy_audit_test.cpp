// The energy audit of deformable contacts (issue 23, point 4: "no energy from nowhere"):
// random drops and throws of deformable balls on a plane, with the stiffness and the damping
// drawn over the whole range the loader accepts (lib/scene/loader.cpp: 0 < k <= 1e12 N/m^3,
// 0 <= beta <= 1000 s/m), a fixed seed. No actuator acts, so after every contact the ball's
// mechanical energy (kinetic, linear and angular, plus gravity's) must not exceed what it
// had before it.
//
// The energy is the one symplectic Euler keeps exactly in free flight: its velocities lag
// half a kick behind the positions, so E = m v^2/2 + w.Iw/2 + m g y - (h/2) m g v_y, with h
// the substep length of the timestep, is constant between contacts to round-off (without
// the last term it would swing by m g h |v| / 2 over a flight). A contact is the span of
// timesteps in which some substep found the ball's rest surface at or below the plane; the
// energies compared are those of the free timestep ends either side.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "sanitized.h"
#include "sim/builders.h"
#include "sim/world.h"

namespace guidesim {
namespace {

struct Case {
  double k = 0, beta = 0, R = 0, T = 0, mass = 0, height = 0, vx = 0, spin = 0;
  std::string Describe() const {
    char s[256];
    std::snprintf(s, sizeof s,
                  "k %.3g N/m^3, beta %.3g s/m, R %.3g m, T %.3g m, m %.3g kg, dropped %.3g m, "
                  "thrown at %.3g m/s, spin %.3g rad/s",
                  k, beta, R, T, mass, height, vx, spin);
    return s;
  }
};

Model DropScene(const Case& c, double duration) {
  Model m = test::EmptyModel(duration);
  m.bodies.push_back(test::Ground());
  Body b = test::SphereBody("ball", c.R, Vec3(0, c.R + c.height, 0));
  b.mass = c.mass;
  b.velocity = Vec3(c.vx, 0, 0);
  b.angular_velocity = Vec3(0, 0, c.spin);
  Deformable d;
  d.thickness = c.T;
  d.stiffness = c.k;
  d.damping = c.beta;
  b.deformable = d;
  m.bodies.push_back(b);
  return m;
}

// Symplectic Euler's free-flight energy of body 1 (see the file's comment), J.
double FlightEnergy(const World& w) {
  const BodyState& s = w.state().bodies[1];
  const double m = *w.model().bodies[1].mass;
  const double g = -w.model().gravity.y();
  const double h = w.model().timestep / w.substeps();
  return w.KineticEnergy(1) + m * g * s.x.y() - 0.5 * h * m * g * s.v.y();
}

struct Audit {
  int contacts = 0;
  double worst_gain = -1e300;  // the largest (E_after - E_before) / E_scale over the contacts
  double worst_time = 0;
  double worst_before = 0, worst_after = 0;
};

// Runs the case and compares the energy across every contact. E_scale: the energy the
// contact could dissipate at most, E_before less the lowest the ball can reach (its core on
// the plane, at rest), so that the bound is relative to what is at stake.
Audit AuditDrop(const Case& c, double duration) {
  const Model model = DropScene(c, duration);  // the World keeps a reference to its Model
  World w(model);
  Audit a;
  const int steps = static_cast<int>(std::lround(duration / w.model().timestep));
  const double g = -w.model().gravity.y();
  double before = FlightEnergy(w);
  bool in_contact = false;
  for (int s = 0; s < steps && !w.failed(); ++s) {
    bool touched = false;  // in any substep: an impact may begin and end inside a timestep
    w.Step([&](const std::vector<BodyState>&, double, const State& after) {
      if (after.bodies[1].x.y() <= c.R) touched = true;
    });
    if (touched) in_contact = true;
    if (w.state().bodies[1].x.y() <= c.R) continue;
    const double e = FlightEnergy(w);
    if (in_contact) {
      ++a.contacts;
      const double scale = std::max(before - c.mass * g * (c.R - c.T), 1e-12);
      const double gain = (e - before) / scale;
      if (gain > a.worst_gain) {
        a.worst_gain = gain;
        a.worst_time = w.state().time;
        a.worst_before = before;
        a.worst_after = e;
      }
      in_contact = false;
    }
    before = e;
  }
  if (w.failed()) {
    a.worst_gain = 1e300;
    a.worst_time = w.state().time;
  }
  return a;
}

// The bound on the energy a contact may appear to gain: the explicit pressure integrates a
// bounce to e within +-1.7e-3 at omega h <= 0.7 (research note, section 2), so 1 % of the
// energy at stake covers the substep guard's omega h <= 0.3 with room for the hold rule.
constexpr double kGainBound = 0.01;

TEST(EnergyAudit, NoDeformableContactGainsEnergy) {
  std::mt19937_64 rng(23);  // fixed seed: the same cases every run
  std::uniform_real_distribution<double> u(0, 1);
  auto log_uniform = [&](double lo, double hi) {
    return lo * std::pow(hi / lo, u(rng));
  };
  // 200 cases take ~3 s (Release); 1200 (tried once) gave a worst gain of 1.05e-3. Under the
  // sanitizers (84 s for 200) the first 50, the same cases.
  const int kCases = test::SanitizedShare(200, 4);
  int failures = 0, contacts = 0;
  double worst = -1e300;
  for (int i = 0; i < kCases; ++i) {
    Case c;
    // Over the loader's ranges (k up to kMaxStiffness, beta up to kMaxFleshDamping); the lower
    // ends far below what a ball of this weight can stand on (its core then carries it).
    c.k = log_uniform(1e2, 1e12);
    c.beta = u(rng) < 0.2 ? 0.0 : log_uniform(1e-3, 1e3);
    c.R = 0.05 + 0.45 * u(rng);
    c.T = c.R * (0.05 + 0.9 * u(rng));
    c.mass = log_uniform(0.1, 100);
    c.height = log_uniform(1e-3, 5);
    const bool thrown = u(rng) < 0.5;
    c.vx = thrown ? 5 * u(rng) : 0;
    c.spin = thrown ? 20 * (u(rng) - 0.5) : 0;
    const Audit a = AuditDrop(c, 3);
    contacts += a.contacts;
    worst = std::max(worst, a.worst_gain);
    if (a.worst_gain > kGainBound) {
      ++failures;
      ADD_FAILURE() << "case " << i << " (" << c.Describe() << "): at t = " << a.worst_time
                    << " s the ball left the floor with " << a.worst_after << " J after "
                    << a.worst_before << " J (gain " << a.worst_gain << " of the energy at stake)";
    }
  }
  std::printf("energy audit: %d cases, %d contacts, worst gain %.3g of the energy at stake, "
              "%d cases over %.3g\n",
              kCases, contacts, worst, failures, kGainBound);
  EXPECT_GT(contacts, kCases);  // the audit did look at contacts
}

// The repro of issue 23 point 4 (shared/repro/stiff_flesh_energy_gain.yaml): k = 1e10, beta
// 0.3, dropped 2.75 m. At t = 2.3 s, from a hop under 1 cm, it left the floor at 16 m/s.
TEST(EnergyAudit, StiffDampedBallDoesNotLeapFromASmallHop) {
  Case c;
  c.k = 1e10;
  c.beta = 0.3;
  c.R = 0.25;
  c.T = 0.1;
  c.mass = 1;
  c.height = 2.75;
  const Audit a = AuditDrop(c, 4);
  std::printf("k 1e10, beta 0.3, from 2.75 m: %d contacts, worst gain %.3g (t = %.3g s)\n",
              a.contacts, a.worst_gain, a.worst_time);
  EXPECT_LE(a.worst_gain, kGainBound) << "at t = " << a.worst_time << " s: " << a.worst_after
                                      << " J after " << a.worst_before << " J";
}

// With an actuator: a deformable ball dropped on a guided rigid platform that hovers on its
// path (translation actuator, compensating gravity). The platform's actuator works when the
// ball lands (it pushes back to its path), so the pair's mechanical energy after each contact
// may exceed what it had before by that work W = sum over substeps of F . dx, no more. 40
// cases, k over 1e3..1e12 N/m^3, beta 0 or 1e-3..1e3 s/m: worst 2.2e-3 of the energy at
// stake (before, at 1b42d83: 9.1e5).
TEST(EnergyAudit, NoContactGainsMoreThanTheActuatorsWork) {
  std::mt19937_64 rng(2305);
  std::uniform_real_distribution<double> u(0, 1);
  auto log_uniform = [&](double lo, double hi) { return lo * std::pow(hi / lo, u(rng)); };
  // Under the sanitizers (28 s for 40) the first 20, the same cases.
  const int kCases = test::SanitizedShare(40, 2);
  int contacts = 0, failures = 0;
  double worst = -1e300, work_total = 0;
  for (int i = 0; i < kCases; ++i) {
    const double k = log_uniform(1e3, 1e12);
    const double beta = u(rng) < 0.2 ? 0.0 : log_uniform(1e-3, 1e3);
    const double R = 0.05 + 0.2 * u(rng), T = R * (0.1 + 0.8 * u(rng));
    const double mass = log_uniform(0.1, 5), height = log_uniform(0.01, 3);
    Model m = test::EmptyModel(3);
    Body platform = test::BoxBody("platform", Vec3(1, 0.2, 1), Vec3(0, 0.5, 0));
    platform.mass = 5;
    TranslationActuator ta;
    ta.max_force = 500;
    ta.basic_distance = 0.1;
    ta.keys = {Vec3(0, 0.5, 0), Vec3(0, 0.5001, 0)};
    platform.translation = ta;
    m.bodies.push_back(platform);
    Body b = test::SphereBody("ball", R, Vec3(0, 0.6 + R + height, 0));
    b.mass = mass;
    Deformable d;
    d.thickness = T;
    d.stiffness = k;
    d.damping = beta;
    b.deformable = d;
    m.bodies.push_back(b);
    World w(m);
    const double g = -m.gravity.y();
    double work = 0;  // the actuator's, since the start (J)
    Vec3 force_used = Vec3::Zero();  // the actuator's force over the last timestep (N)
    // Both bodies' free-flight energies, the half-kick term with each body's whole
    // acceleration (the platform's: gravity and its actuator's force of the last timestep).
    auto energy = [&]() {
      const double h = m.timestep / w.substeps();
      double e = 0;
      for (size_t j = 0; j < 2; ++j) {
        const BodyState& s = w.state().bodies[j];
        const double mj = *m.bodies[j].mass;
        e += w.KineticEnergy(j) + mj * g * s.x.y() - 0.5 * h * mj * g * s.v.y();
      }
      return e + 0.5 * h * force_used.dot(w.state().bodies[0].v);
    };
    double before = energy(), work_before = 0;
    bool in_contact = false;
    const int steps = static_cast<int>(std::lround(3 / m.timestep));
    for (int s = 0; s < steps && !w.failed(); ++s) {
      bool touched = false;
      w.Step([&](const std::vector<BodyState>& pre, double, const State& after) {
        work += after.guidance[0].force.dot(after.bodies[0].x - pre[0].x);
        force_used = after.guidance[0].force;
        // The rest surface within the platform's top face (0.1 above its centre).
        if (after.bodies[1].x.y() - after.bodies[0].x.y() <= 0.1 + R) touched = true;
      });
      if (touched) in_contact = true;
      if (w.state().bodies[1].x.y() - w.state().bodies[0].x.y() <= 0.1 + R) continue;
      const double e = energy();
      if (in_contact) {
        ++contacts;
        const double w_done = work - work_before;
        // At stake: the drop's energy down to the ball's core on the platform, and the work.
        const double scale = mass * g * (height + T) + std::abs(w_done);
        const double gain = (e - before - w_done) / scale;
        worst = std::max(worst, gain);
        if (gain > kGainBound) {
          ++failures;
          ADD_FAILURE() << "case " << i << ": k " << k << " N/m^3, beta " << beta << " s/m, R " << R
                        << " m, T " << T << " m, m " << mass << " kg, dropped " << height
                        << " m: at t = " << w.state().time << " s, " << e << " J after " << before
                        << " J with " << w_done << " J of actuator work (gain " << gain << ")";
        }
        in_contact = false;
      }
      before = e;
      work_before = work;
    }
    work_total += std::abs(work);
    EXPECT_FALSE(w.failed()) << "case " << i << ": " << w.state().failure;
  }
  std::printf("energy audit with an actuator: %d cases, %d contacts, worst gain beyond the "
              "actuator's work %.3g of the energy at stake (|work| %.3g J in all)\n",
              kCases, contacts, worst, work_total);
  EXPECT_GT(contacts, kCases / 2);
}

}  // namespace
}  // namespace guidesim
