#include "sim/advice.h"

#include <cmath>
#include <cstdio>
#include <string>

#include "control/target.h"
#include "deform/contact.h"
#include "deform/field.h"
#include "math/spline.h"
#include "sim/flesh_contacts.h"
#include "sim/mass.h"
#include "sim/world.h"

namespace guidesim {
namespace {

std::string G(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

}  // namespace

std::vector<Diagnostic> Advise(const Model& model) {
  std::vector<Diagnostic> out;
  const double g = model.gravity.norm();
  const double dt = model.timestep;
  if (dt > World::kSensorTime) {
    out.push_back({model.timestep_loc.value_or(FileLoc{model.file, 0, 0}),
                   "timestep " + G(dt) + " s is longer than the sensor's time constant, " +
                       G(World::kSensorTime) + " s: a collision would be learned as a lasting " +
                       "action and cancelled by the actuators instead of deflecting the body " +
                       "(paper 4.2); a timestep of 0.02 s is the usual"});
  }
  for (const Body& b : model.bodies) {
    if (b.is_static) continue;
    const double mass = BodyMassProperties(b).mass;
    const double available = model.duration - b.spawn_time;
    if (b.translation) {
      const TranslationActuator& ta = *b.translation;
      if (g > 0 && ta.max_force < mass * g) {
        out.push_back({ta.loc, "body '" + b.name + "': max_force " + G(ta.max_force) +
                                   " N cannot hold the body against gravity, its weight m |g| " +
                                   "being " + G(mass * g) + " N (" + G(mass) +
                                   " kg): it will sag below its path"});
      }
      const double cruise = ta.alpha * ta.basic_distance / dt;
      if (!ta.loop && cruise > 0 && available > 0) {
        const CardinalSpline path(ta.keys, ta.tension, ta.loop);
        const double length = PathLength(path, path.MaxParam());
        if (length / cruise > available) {
          out.push_back({ta.loc, "body '" + b.name + "': at its cruise speed alpha x " +
                                     "basic_distance / timestep = " + G(cruise) + " m/s, its " +
                                     G(length) + " m path takes " + G(length / cruise) +
                                     " s, longer than the " + G(available) +
                                     " s the shot gives it: it will not reach its last key"});
        }
      }
    }
    if (b.rotation_actuator) {
      // The same for the orientation path: alpha x basic_angle per timestep at most.
      const RotationActuator& ra = *b.rotation_actuator;
      const double cruise = ra.alpha * ra.basic_angle / dt;
      // sync: translation: its progress is the translation's (warned about above).
      if (!ra.loop && ra.sync == RotationSync::kNone && cruise > 0 && available > 0) {
        const QuatSpline path(ra.keys, ra.loop, ra.turns);
        const double angle = PathAngle(path, path.MaxParam());
        if (angle / cruise > available) {
          out.push_back({ra.loc, "body '" + b.name + "': at its cruise speed alpha x " +
                                     "basic_angle / timestep = " + G(RadToDeg(cruise)) +
                                     " deg/s, its " + G(RadToDeg(angle)) +
                                     " deg orientation path takes " + G(angle / cruise) +
                                     " s, longer than the " + G(available) +
                                     " s the shot gives it: it will not reach its last key"});
        }
      }
    }
    if (b.deformable && g > 0) {
      // The impact of a fall from its initial height to y = 0 (its speed as given, plus
      // gravity), against a rigid floor: the sphere's closed forms with R the smallest radius.
      const deform::Flesh flesh = deform::FleshOf(b.shape, *b.deformable);
      const double height = std::max(0.0, b.position.dot(-model.gravity / g));
      const double v = std::sqrt(b.velocity.squaredNorm() + 2 * g * height);
      const double R = flesh.thickness + (flesh.core.kind == deform::Core::Kind::kBox
                                              ? flesh.core.half_size.minCoeff()
                                              : flesh.core.radius);
      const double k = flesh.stiffness;
      const double d = std::min(std::cbrt(3 * mass * v * v / (2 * kPi * k * R)), flesh.thickness);
      const double K = deform::SpherePlaneStiffness(k, R, d);
      const double need = std::ceil(dt * std::sqrt(K / mass) / FleshContacts::kOmegaH);
      if (need > FleshContacts::kMaxSubsteps) {
        out.push_back({b.deformable->loc,
                       "body '" + b.name + "': its flesh (stiffness " + G(k) +
                           " N/m^3) landing at " + G(v) + " m/s would need about " + G(need) +
                           " substeps per timestep, more than the " +
                           std::to_string(FleshContacts::kMaxSubsteps) +
                           " allowed: it would be made softer for those timesteps (lower the "
                           "stiffness or the timestep)"});
      }
    }
  }
  return out;
}

std::vector<Diagnostic> Notes(const Model& model) {
  std::vector<Diagnostic> out;
  auto note = [&](const std::string& who, const std::vector<Vec3>& turns,
                  const std::vector<FileLoc>& locs, const FileLoc& fallback) {
    for (size_t i = 0; i < turns.size(); ++i) {
      const double angle = turns[i].norm();
      if (!(angle > kPi)) continue;
      const Vec3 axis = turns[i] / angle;
      const double deg = RadToDeg(angle);
      const int pieces = QuatSpline::PiecesFor(angle);
      double short_way = std::abs(RadToDeg(std::remainder(angle, 2 * kPi)));
      if (short_way < 1e-9) short_way = 0;  // whole turns: the short way stays put
      char what[320];
      std::snprintf(what, sizeof what,
                    "%s: rotation key %zu turns %s degrees about [%s, %s, %s] from key %zu, as "
                    "written (in %d pieces), not the short way (%s degrees)",
                    who.c_str(), i + 1, G(deg).c_str(), G(axis.x()).c_str(), G(axis.y()).c_str(),
                    G(axis.z()).c_str(), i, pieces, G(short_way).c_str());
      out.push_back({i + 1 < locs.size() ? locs[i + 1] : fallback, what});
    }
  };
  for (const Body& b : model.bodies) {
    if (b.rotation_actuator) {
      note("body '" + b.name + "'", b.rotation_actuator->turns, b.rotation_actuator->key_locs,
           b.rotation_actuator->loc);
    }
  }
  for (const Script& sc : model.scripts) {
    for (const ScriptStateDef& st : sc.states) {
      for (const ScriptAction& a : st.enter) {
        if (a.kind != ScriptAction::Kind::kSetPath || a.rotation_turns.empty()) continue;
        note("script '" + sc.name + "': set_path of body '" +
                 model.bodies[static_cast<size_t>(a.actuator.body)].name + "'",
             a.rotation_turns, {}, a.loc);
      }
    }
  }
  return out;
}

}  // namespace guidesim
