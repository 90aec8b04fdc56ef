#include "shot/manifest.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <string_view>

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

std::string FrameLook(int width, int height, int samples, const std::string& overlays) {
  const int v[3] = {width, height, samples};
  std::uint64_t h = Fnv1a64(v, sizeof v);
  h = Fnv1a64(overlays.data(), overlays.size(), h);
  return HashHex(h);
}

std::string FrameFileName(std::int64_t frame) {
  char name[32];
  std::snprintf(name, sizeof name, "frame_%05lld.png", static_cast<long long>(frame));
  return name;
}

bool ParseFrameFileName(const std::string& name, std::int64_t* frame) {
  constexpr std::string_view kPrefix = "frame_", kSuffix = ".png";
  if (name.size() < kPrefix.size() + 5 + kSuffix.size() || name.size() > 32 ||
      name.compare(0, kPrefix.size(), kPrefix) != 0 ||
      name.compare(name.size() - kSuffix.size(), kSuffix.size(), kSuffix) != 0) {
    return false;
  }
  long long n = 0;
  for (size_t i = kPrefix.size(); i < name.size() - kSuffix.size(); ++i) {
    if (name[i] < '0' || name[i] > '9' || n > 1'000'000'000'000LL) return false;
    n = n * 10 + (name[i] - '0');
  }
  *frame = n;
  return FrameFileName(n) == name;  // the canonical spelling only
}

namespace {
bool IsHashHex(const std::string& s) {
  return s.size() == 16 && s.find_first_not_of("0123456789abcdef") == std::string::npos;
}
}  // namespace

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
  j["overlays"] = overlays;
  j["frames"] = nlohmann::ordered_json::object();
  std::string text = j.dump(1);  // ends with "frames": {}, then the closing brace
  if (frames.empty()) return text + "\n";
  // The frames as dump(1) would write them, but in linear time: ordered_json looks every key
  // up linearly, so 20,000 frames took minutes. Names and hashes are plain ASCII (FromJson
  // takes no other), so they need no escaping.
  text.resize(text.size() - 4);  // "{}\n}"
  text.reserve(text.size() + frames.size() * 64 + 8);
  text += "{\n";
  bool first = true;
  for (const auto& [name, entry] : frames) {
    if (!first) text += ",\n";
    first = false;
    text += "  \"" + name + "\": {\n   \"state_hash\": \"fnv1a64:" + entry.state_hash +
            "\",\n   \"look\": \"fnv1a64:" + entry.look + "\"\n  }";
  }
  text += "\n }\n}\n";
  return text;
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
    out->overlays = j.contains("overlays") ? j.at("overlays").get<std::string>() : "";
    out->frames.clear();
    for (const auto& [name, v] : j.at("frames").items()) {
      std::int64_t frame = 0;
      if (!ParseFrameFileName(name, &frame) || frame >= out->frame_count) {
        return Status::Error("it lists '" + name.substr(0, 80) +
                             "', which is no frame of its shot (frame_00000.png to " +
                             FrameFileName(std::max(0, out->frame_count - 1)) + ")");
      }
      const std::string hash = strip(v.at("state_hash").get<std::string>());
      if (!IsHashHex(hash)) {
        return Status::Error("the state hash of " + name + " is not 16 hex digits");
      }
      const std::string look = v.contains("look") ? strip(v.at("look").get<std::string>()) : "";
      if (!look.empty() && !IsHashHex(look)) {
        return Status::Error("the look of " + name + " is not 16 hex digits");
      }
      out->frames.emplace_hint(out->frames.end(), name, FrameEntry{hash, look});
    }
  } catch (const nlohmann::json::exception& e) {
    return Status::Error(std::string("malformed manifest: ") + e.what());
  }
  return OkStatus();
}

}  // namespace guidesim
