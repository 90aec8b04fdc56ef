#include "shot/manifest.h"

#include <nlohmann/json.hpp>

#include <cstdio>

namespace guidesim {

std::uint64_t HashPoses(const std::vector<BodyPose>& poses) {
  std::uint64_t h = Fnv1a64(nullptr, 0);
  for (const BodyPose& p : poses) {
    const double v[8] = {p.position.x(), p.position.y(), p.position.z(), p.rotation.w(),
                         p.rotation.x(), p.rotation.y(), p.rotation.z(), p.visible ? 1.0 : 0.0};
    h = Fnv1a64(v, sizeof v, h);
  }
  return h;
}

bool Manifest::SameShot(const Manifest& o) const {
  return version == o.version && scene_hash == o.scene_hash && fps == o.fps &&
         width == o.width && height == o.height && samples == o.samples &&
         frame_count == o.frame_count;
}

std::string Manifest::ToJson() const {
  nlohmann::ordered_json j;
  j["guidesim"] = version;
  j["scene_hash"] = "fnv1a64:" + scene_hash;
  j["fps"] = fps;
  j["width"] = width;
  j["height"] = height;
  j["samples"] = samples;
  j["frame_count"] = frame_count;
  nlohmann::ordered_json f = nlohmann::ordered_json::object();
  for (const auto& [name, hash] : frames) f[name] = {{"state_hash", "fnv1a64:" + hash}};
  j["frames"] = f;
  return j.dump(1) + "\n";
}

Status Manifest::FromJson(const std::string& text, Manifest* out) {
  const nlohmann::json j = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
  auto strip = [](const std::string& s) {
    return s.rfind("fnv1a64:", 0) == 0 ? s.substr(8) : s;
  };
  try {
    if (!j.is_object() || !j.contains("guidesim") || !j.contains("frames")) {
      return Status::Error("not a guidesim manifest");
    }
    out->version = j.at("guidesim").get<std::string>();
    out->scene_hash = strip(j.at("scene_hash").get<std::string>());
    out->fps = j.at("fps").get<double>();
    out->width = j.at("width").get<int>();
    out->height = j.at("height").get<int>();
    out->samples = j.at("samples").get<int>();
    out->frame_count = j.at("frame_count").get<int>();
    out->frames.clear();
    for (const auto& [name, v] : j.at("frames").items()) {
      out->frames[name] = strip(v.at("state_hash").get<std::string>());
    }
  } catch (const nlohmann::json::exception& e) {
    return Status::Error(std::string("malformed manifest: ") + e.what());
  }
  return OkStatus();
}

}  // namespace guidesim
