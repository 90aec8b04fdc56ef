#include "render/overlay_builder.h"

#include <cmath>
#include <string>
#include <utility>

#include "math/spline.h"

namespace guidesim {

OverlayBuilder::OverlayBuilder(const Model& model) : model_(model) {
  auto add_path = [&](const std::vector<Vec3>& keys, double tension, bool loop) {
    const CardinalSpline path(keys, tension, loop);
    std::vector<Vec3> line;
    const double end = path.MaxParam();
    const int samples = static_cast<int>(std::ceil(end * kPathSamplesPerKey));
    for (int k = 0; k <= samples; ++k) line.push_back(path.Eval(end * k / samples));
    paths_.push_back(std::move(line));
  };
  for (size_t i = 0; i < model.bodies.size(); ++i) {
    const Body& body = model.bodies[i];
    if (!body.translation) continue;
    guided_.push_back(static_cast<int>(i));
    add_path(body.translation->keys, body.translation->tension, body.translation->loop);
  }
  // And every path a script may switch a body to (set_path): a frame does not say which one
  // a body is on, so all are drawn from the start.
  for (const Script& script : model.scripts) {
    for (const ScriptStateDef& st : script.states) {
      for (const ScriptAction& a : st.enter) {
        if (a.kind == ScriptAction::Kind::kSetPath && a.actuator.kind == ActuatorKind::kTranslation) {
          add_path(a.keys, a.tension, a.loop);
        }
      }
    }
  }
  history_.resize(guided_.size());
  trails_.resize(guided_.size());
}

Status OverlayBuilder::Advance(const FrameSnapshot& frame) {
  const std::string at = "overlay: frame " + std::to_string(frame.frame) + ": ";
  if (frame.frame != next_frame_) {
    return Status::Error("overlay: got frame " + std::to_string(frame.frame) + " where frame " +
                         std::to_string(next_frame_) +
                         " was due (the trails need every frame from 0, in order)");
  }
  if (frame.poses.size() != model_.bodies.size()) {
    return Status::Error(at + std::to_string(frame.poses.size()) + " poses for " +
                         std::to_string(model_.bodies.size()) + " bodies");
  }
  if (frame.guides.size() != guided_.size()) {
    return Status::Error(at + std::to_string(frame.guides.size()) + " guide marks for " +
                         std::to_string(guided_.size()) + " bodies with a translation actuator");
  }
  for (size_t k = 0; k < guided_.size(); ++k) {
    if (frame.guides[k].body != guided_[k]) {
      return Status::Error(at + "guide mark " + std::to_string(k) + " is of body " +
                           std::to_string(frame.guides[k].body) + ", not of body '" +
                           model_.bodies[static_cast<size_t>(guided_[k])].name + "' (" +
                           std::to_string(guided_[k]) + ")");
    }
  }
  for (size_t k = 0; k < guided_.size(); ++k) {
    const std::vector<Vec3>& points = frame.guides[k].trail;
    history_[k].insert(history_[k].end(), points.begin(), points.end());
  }
  ++next_frame_;
  return OkStatus();
}

Status OverlayBuilder::Frame(const FrameSnapshot& frame, OverlayData* out) {
  if (Status s = Advance(frame); !s.ok()) return s;
  out->paths = paths_;
  out->targets.clear();
  out->forces.clear();
  out->contacts.clear();
  for (size_t k = 0; k < guided_.size(); ++k) {
    const GuideMark& mark = frame.guides[k];
    if (!mark.active) continue;
    const Vec3& position = frame.poses[static_cast<size_t>(guided_[k])].position;
    out->targets.push_back(mark.target);
    trails_[k] = history_[k];
    trails_[k].push_back(position);
    out->forces.push_back({position, mark.force});
  }
  out->trails = trails_;
  for (const ContactMark& c : frame.contacts) {
    out->contacts.push_back({c.point, kContactArrowLength * c.normal});
  }
  return OkStatus();
}

}  // namespace guidesim
