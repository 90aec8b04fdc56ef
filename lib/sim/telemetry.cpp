#include "sim/telemetry.h"

#include <charconv>
#include <string>
#include <vector>

namespace guidesim {

const char* TelemetryHeader() {
  return "time,body,px,py,pz,qw,qx,qy,qz,vx,vy,vz,wx,wy,wz,target_u,tx,ty,tz,path_dist,fx,fy,"
         "fz,f_sat,ext_fx,ext_fy,ext_fz,target_ru,rot_err,mx,my,mz,m_sat";
}

const char* EventsHeader() { return "time,script,from,to,event"; }

void AppendEventRow(const World& world, const ScriptLogEntry& e, std::string* out) {
  const Script& script = world.model().scripts[static_cast<size_t>(e.script)];
  AppendNumber(e.time, out);
  *out += ',';
  *out += script.name;
  *out += ',';
  if (e.from >= 0) *out += script.states[static_cast<size_t>(e.from)].name;
  *out += ',';
  *out += script.states[static_cast<size_t>(e.to)].name;
  *out += ',';
  *out += e.event;
  *out += '\n';
}

const char* ContactsHeader() {
  return "time,body_a,body_b,kind,fn,fx,fy,fz,tx,ty,tz,depth_a,depth_b,area,cop_x,cop_y,cop_z,"
         "nx,ny,nz,substeps";
}

std::int64_t AppendContactRows(const World& world, std::string* out) {
  std::vector<World::ContactReport> reports;
  world.ContactReports(&reports);
  const Model& model = world.model();
  for (const World::ContactReport& r : reports) {
    AppendNumber(world.state().time, out);
    *out += ',';
    *out += model.bodies[static_cast<size_t>(r.body_a)].name;
    *out += ',';
    *out += model.bodies[static_cast<size_t>(r.body_b)].name;
    *out += r.kind == World::ContactReport::Kind::kRigid        ? ",rigid"
            : r.kind == World::ContactReport::Kind::kDeformable ? ",deformable"
                                                                 : ",core";
    for (double v : {r.force.dot(r.normal), r.force.x(), r.force.y(), r.force.z(), r.torque.x(),
                     r.torque.y(), r.torque.z(), r.depth_a, r.depth_b, r.area,
                     r.centre_of_pressure.x(), r.centre_of_pressure.y(), r.centre_of_pressure.z(),
                     r.normal.x(), r.normal.y(), r.normal.z()}) {
      *out += ',';
      AppendNumber(v, out);
    }
    *out += ',';
    *out += std::to_string(world.substeps());
    *out += '\n';
  }
  return static_cast<std::int64_t>(reports.size());
}

void AppendNumber(double value, std::string* out) {
  if (value == 0) value = 0;  // no "-0"
  char buf[32];
  const auto res = std::to_chars(buf, buf + sizeof buf, value);
  out->append(buf, res.ptr);
}

void AppendTelemetryRows(const World& world, std::string* out) {
  const State& state = world.state();
  const Model& model = world.model();
  for (size_t i = 0; i < state.bodies.size(); ++i) {
    const BodyState& b = state.bodies[i];
    if (!b.active) continue;  // no rows before the body's spawn_time
    AppendNumber(state.time, out);
    *out += ',';
    *out += model.bodies[i].name;
    const Vec3 p = world.OriginPosition(i);
    for (double v : {p.x(), p.y(), p.z(), b.q.w(), b.q.x(), b.q.y(), b.q.z(), b.v.x(), b.v.y(),
                     b.v.z(), b.w.x(), b.w.y(), b.w.z()}) {
      *out += ',';
      AppendNumber(v, out);
    }
    // Guidance columns: empty for bodies without that actuator.
    const GuidanceState& g = state.guidance[i];
    auto numbers = [&](std::initializer_list<double> values) {
      for (double v : values) {
        *out += ',';
        AppendNumber(v, out);
      }
    };
    if (g.has_translation) {
      numbers({g.target_u, g.target.x(), g.target.y(), g.target.z(), g.path_dist, g.force.x(),
               g.force.y(), g.force.z(), g.force_saturated ? 1.0 : 0.0, g.external_force.x(),
               g.external_force.y(), g.external_force.z()});
    } else {
      out->append(12, ',');  // target_u .. ext_fz
    }
    if (g.has_rotation) {
      numbers({g.target_ru, g.rot_err, g.torque.x(), g.torque.y(), g.torque.z(),
               g.torque_saturated ? 1.0 : 0.0});
    } else {
      out->append(6, ',');  // target_ru .. m_sat
    }
    *out += '\n';
  }
}

}  // namespace guidesim
