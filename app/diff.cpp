#include "app/diff.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <system_error>
#include <vector>

#include "app/commands.h"
#include "app/common.h"
#include "core/atomic_file.h"
#include "core/status.h"
#include "io/image_diff.h"
#include "io/png.h"

namespace guidesim {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

enum class FrameStatus { kOk, kFail, kSizeMismatch, kUnreadable };

const char* StatusName(FrameStatus s) {
  switch (s) {
    case FrameStatus::kOk:
      return "ok";
    case FrameStatus::kFail:
      return "FAIL";
    case FrameStatus::kSizeMismatch:
      return "SIZE";
    case FrameStatus::kUnreadable:
      return "UNREADABLE";
  }
  return "?";
}

const char* StatusJson(FrameStatus s) {
  switch (s) {
    case FrameStatus::kOk:
      return "ok";
    case FrameStatus::kFail:
      return "fail";
    case FrameStatus::kSizeMismatch:
      return "size_mismatch";
    case FrameStatus::kUnreadable:
      return "unreadable";
  }
  return "?";
}

struct FrameResult {
  std::string name;
  FrameStatus status = FrameStatus::kOk;
  int max_diff = 0;
  std::int64_t differing = 0;
  std::int64_t pixels = 0;
  double fraction = 0.0;
  double psnr = 0.0;
  int ref_w = 0, ref_h = 0, new_w = 0, new_h = 0;
  std::string error;
};

bool IsFrameName(const std::string& n) {
  return n.size() > 10 && n.rfind("frame_", 0) == 0 && n.compare(n.size() - 4, 4, ".png") == 0;
}

// Names of the frame_*.png regular files in `dir`, sorted.
Status ListFrames(const fs::path& dir, std::vector<std::string>* names) {
  std::error_code ec;
  fs::directory_iterator it(dir, ec), end;
  if (ec) return Status::Error("cannot read folder '" + dir.string() + "': " + ec.message());
  for (; it != end; it.increment(ec)) {
    if (ec) return Status::Error("cannot read folder '" + dir.string() + "': " + ec.message());
    const std::string n = it->path().filename().string();
    std::error_code ec2;
    if (IsFrameName(n) && it->is_regular_file(ec2)) names->push_back(n);
  }
  std::sort(names->begin(), names->end());
  return OkStatus();
}

std::string PsnrText(double p) {
  if (std::isinf(p)) return "inf";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", p);
  return buf;
}

FrameResult Compare(const std::string& name, const fs::path& ref, const fs::path& cand,
                    const DiffArgs& args, Image* heat) {
  FrameResult r;
  r.name = name;
  Image a, b;
  Status read = ReadPng(ref.string(), &a);
  if (read.ok()) read = ReadPng(cand.string(), &b);
  if (!read.ok()) {
    r.status = FrameStatus::kUnreadable;
    r.error = read.message();
    return r;
  }
  r.ref_w = a.width, r.ref_h = a.height, r.new_w = b.width, r.new_h = b.height;
  if (a.width != b.width || a.height != b.height) {
    r.status = FrameStatus::kSizeMismatch;
    return r;
  }
  ImageDiff d;
  if (Status s = CompareImages(a, b, args.max_diff, &d); !s.ok()) {  // sizes checked above
    r.status = FrameStatus::kSizeMismatch;
    return r;
  }
  r.max_diff = d.max_channel_diff;
  r.differing = d.differing_pixels;
  r.pixels = d.pixels;
  r.fraction = d.differing_fraction;
  r.psnr = d.psnr;
  const std::optional<double> fraction_limit = FractionLimit(args);
  const bool fraction_ok = !fraction_limit || r.fraction <= *fraction_limit;
  const bool psnr_ok = !args.min_psnr || r.psnr >= *args.min_psnr;
  r.status = fraction_ok && psnr_ok ? FrameStatus::kOk : FrameStatus::kFail;
  if (heat && r.max_diff > 0 && !HeatMap(a, b, heat).ok()) *heat = Image();  // same sizes
  return r;
}

json FrameJson(const FrameResult& r) {
  json j;
  j["name"] = r.name;
  j["status"] = StatusJson(r.status);
  if (r.status == FrameStatus::kOk || r.status == FrameStatus::kFail) {
    j["max_diff"] = r.max_diff;
    j["differing_pixels"] = r.differing;
    j["pixels"] = r.pixels;
    j["fraction"] = r.fraction;
    if (std::isinf(r.psnr)) {
      j["psnr"] = "inf";
    } else {
      j["psnr"] = r.psnr;
    }
  } else if (r.status == FrameStatus::kSizeMismatch) {
    j["ref_size"] = {r.ref_w, r.ref_h};
    j["new_size"] = {r.new_w, r.new_h};
  } else {
    j["error"] = r.error;
  }
  return j;
}

int Usage(const std::string& msg) {
  std::cerr << "diff: error: " << msg << "\n";
  return kExitUsage;
}

}  // namespace

std::optional<double> FractionLimit(const DiffArgs& args) {
  if (args.max_fraction) return args.max_fraction;
  if (args.min_psnr) return std::nullopt;
  return 0.0;
}

int RunDiff(const DiffArgs& args) {
  if (args.max_diff < 0 || args.max_diff > 255) return Usage("--max-diff must be 0..255");
  if (args.max_fraction && !(*args.max_fraction >= 0.0 && *args.max_fraction <= 1.0)) {
    return Usage("--max-fraction must be 0..1");
  }
  if (args.min_psnr && !(*args.min_psnr >= 0.0 && *args.min_psnr <= kMaxPsnrDb)) {
    return Usage("--psnr must be 0..1000 (dB)");
  }
  const fs::path ref(args.ref), cand(args.cand);
  std::error_code ec;
  for (const fs::path& p : {ref, cand}) {
    if (!fs::exists(p, ec)) return Usage("'" + p.string() + "' does not exist");
  }
  const bool ref_dir = fs::is_directory(ref, ec), cand_dir = fs::is_directory(cand, ec);
  const bool ref_file = fs::is_regular_file(ref, ec), cand_file = fs::is_regular_file(cand, ec);
  if (!((ref_dir && cand_dir) || (ref_file && cand_file))) {
    return Usage("REF and NEW must be two folders or two PNG files: '" + ref.string() +
                 "' is a " + (ref_dir ? "folder" : ref_file ? "file" : "special file") +
                 ", '" + cand.string() + "' is a " +
                 (cand_dir ? "folder" : cand_file ? "file" : "special file"));
  }
  if (!args.out.empty()) {
    // Heat maps carry the frames' names: never write them over REF's or NEW's frames.
    for (const fs::path& p : {ref, cand}) {
      const fs::path dir = ref_dir ? p : p.parent_path().empty() ? fs::path(".") : p.parent_path();
      if (fs::exists(args.out, ec) && fs::equivalent(args.out, dir, ec)) {
        return Usage("--out '" + args.out + "' must not be REF's or NEW's folder");
      }
    }
  }

  // The pairs to compare, and the frames present on one side only.
  std::vector<std::string> names, missing, extra;
  if (ref_dir) {
    std::vector<std::string> rn, nn;
    Status listed = ListFrames(ref, &rn);
    if (listed.ok()) listed = ListFrames(cand, &nn);
    if (!listed.ok()) {
      std::cerr << "diff: error: " << listed.message() << "\n";
      return kExitFailure;
    }
    std::set_intersection(rn.begin(), rn.end(), nn.begin(), nn.end(), std::back_inserter(names));
    std::set_difference(rn.begin(), rn.end(), nn.begin(), nn.end(), std::back_inserter(missing));
    std::set_difference(nn.begin(), nn.end(), rn.begin(), rn.end(), std::back_inserter(extra));
  } else {
    names.push_back(ref.filename().string());
  }

  if (!args.out.empty()) {
    fs::create_directories(args.out, ec);
    if (ec || !fs::is_directory(args.out)) {
      std::cerr << "diff: error: cannot create folder '" << args.out << "'"
                << (ec ? ": " + ec.message() : std::string()) << "\n";
      return kExitFailure;
    }
  }

  // No heat map or report may replace a frame compared (core/atomic_file.h).
  for (const std::string& n : names) {
    ProtectInputFile((ref_dir ? ref / n : ref).string(), "a frame");
    ProtectInputFile((ref_dir ? cand / n : cand).string(), "a frame");
  }
  Folder out_folder;
  if (!args.out.empty()) {
    if (Status s = out_folder.Open(args.out); !s.ok()) {
      std::cerr << "diff: error: " << s.message() << "\n";
      return kExitFailure;
    }
  }
  StopSignals stop_signals;  // Ctrl-C or SIGTERM: stop after the current frame
  std::vector<FrameResult> results;
  bool write_failed = false;
  // The table goes to stdout unless --summary; errors go to stderr either way.
  auto row = [&](const char* fmt, auto... values) {
    if (!args.summary) std::printf(fmt, values...);
  };
  row("%-24s %8s %10s %10s  %s\n", "frame", "max diff", "fraction", "PSNR dB", "status");
  for (const std::string& n : names) {
    if (const int signal = StopSignal(); signal != 0) {
      std::fprintf(stderr, "diff: interrupted (%s) after %zu of %zu frames\n", SignalName(signal),
                   results.size(), names.size());
      return 128 + signal;
    }
    const fs::path rp = ref_dir ? ref / n : ref, np = ref_dir ? cand / n : cand;
    Image heat;
    FrameResult r = Compare(n, rp, np, args, args.out.empty() ? nullptr : &heat);
    if (r.status == FrameStatus::kUnreadable) {
      row("%-24s %8s %10s %10s  %s\n", n.c_str(), "-", "-", "-", StatusName(r.status));
      std::cerr << "diff: error: " << r.error << "\n";
    } else if (r.status == FrameStatus::kSizeMismatch) {
      row("%-24s %8s %10s %10s  %s (%dx%d vs %dx%d)\n", n.c_str(), "-", "-", "-",
          StatusName(r.status), r.ref_w, r.ref_h, r.new_w, r.new_h);
    } else {
      row("%-24s %8d %10.6f %10s  %s\n", n.c_str(), r.max_diff, r.fraction,
          PsnrText(r.psnr).c_str(), StatusName(r.status));
      if (!args.out.empty()) {
        if (r.max_diff > 0) {
          std::string bytes;
          Status s = EncodePng(heat, &bytes);
          if (s.ok()) s = WriteFileAtomically(out_folder, n, bytes);
          if (!s.ok()) {
            std::cerr << "diff: error: " << s.message() << "\n";
            write_failed = true;
          }
        } else if (out_folder.IsRegularFile(n)) {
          (void)out_folder.Remove(n);  // identical now: no heat map, not even an old one
        }
      }
    }
    results.push_back(std::move(r));
  }
  for (const std::string& n : missing) row("%-24s missing from NEW\n", n.c_str());
  for (const std::string& n : extra) row("%-24s extra in NEW\n", n.c_str());

  int failed = 0, size_mismatches = 0;
  for (const FrameResult& r : results) {
    if (r.status == FrameStatus::kFail || r.status == FrameStatus::kUnreadable) ++failed;
    if (r.status == FrameStatus::kSizeMismatch) ++size_mismatches;
  }
  const bool nothing = names.empty() && missing.empty() && extra.empty();
  const bool ok = failed == 0 && size_mismatches == 0 && missing.empty() && extra.empty() &&
                  !nothing;
  if (nothing) std::cerr << "diff: error: no frame_*.png files in REF or NEW\n";
  std::printf("diff: %zu frames compared, %d failed, %zu missing, %zu extra, %d size "
              "mismatches: %s\n",
              names.size(), failed, missing.size(), extra.size(), size_mismatches,
              ok ? "OK" : "FAILED");
  std::fflush(stdout);

  if (!args.json.empty()) {
    json j;
    j["ref"] = args.ref;
    j["new"] = args.cand;
    j["max_diff"] = args.max_diff;
    const std::optional<double> fraction_limit = FractionLimit(args);
    j["max_fraction"] = fraction_limit ? json(*fraction_limit) : json(nullptr);
    j["min_psnr"] = args.min_psnr ? json(*args.min_psnr) : json(nullptr);
    j["frames"] = json::array();
    json sizes = json::array();
    for (const FrameResult& r : results) {
      j["frames"].push_back(FrameJson(r));
      if (r.status == FrameStatus::kSizeMismatch) {
        sizes.push_back({{"name", r.name},
                         {"ref_size", {r.ref_w, r.ref_h}},
                         {"new_size", {r.new_w, r.new_h}}});
      }
    }
    j["missing"] = missing;
    j["extra"] = extra;
    j["size_mismatches"] = sizes;
    j["summary"] = {{"compared", names.size()}, {"failed", failed},
                    {"missing", missing.size()}, {"extra", extra.size()},
                    {"size_mismatches", size_mismatches}, {"ok", ok}};
    if (Status s = WriteFileAtomically(args.json, j.dump(2) + "\n"); !s.ok()) {
      std::cerr << "diff: error: " << s.message() << "\n";
      write_failed = true;
    }
  }
  return ok && !write_failed ? kExitOk : kExitFailure;
}

}  // namespace guidesim
