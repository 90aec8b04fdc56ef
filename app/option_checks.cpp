#include "app/option_checks.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <string>
#include <string_view>
#include <vector>

namespace guidesim {
namespace {

// The whole of `text` as a T; a leading '+' is allowed. False when it is not one, or is past
// what a T holds.
template <typename T>
bool ParseAll(const std::string& text, T* out) {
  std::string_view s(text);
  if (s.size() > 1 && s[0] == '+' && s[1] != '-') s.remove_prefix(1);
  const auto r = std::from_chars(s.data(), s.data() + s.size(), *out);
  return !s.empty() && r.ec == std::errc() && r.ptr == s.data() + s.size();
}

// A number as a person writes it: 1000000, 0.25, 1e-06.
std::string Readable(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

std::string Got(const std::string& input) { return ", got '" + input + "'"; }

}  // namespace

CLI::Validator WholeNumberIn(long long lo, long long hi) {
  const std::string range = std::to_string(lo) + " to " + std::to_string(hi);
  return CLI::Validator(
      [lo, hi, range](std::string& input) {
        long long v = 0;
        if (ParseAll(input, &v) && v >= lo && v <= hi) return std::string();
        return "expected a whole number from " + range + Got(input);
      },
      "whole number, " + range);
}

CLI::Validator WholeNumberOf(std::initializer_list<long long> allowed) {
  const std::vector<long long> values(allowed);
  std::string list;
  for (size_t i = 0; i < values.size(); ++i) {
    list += (i == 0 ? "" : i + 1 == values.size() ? " or " : ", ") + std::to_string(values[i]);
  }
  return CLI::Validator(
      [values, list](std::string& input) {
        long long v = 0;
        if (ParseAll(input, &v) && std::find(values.begin(), values.end(), v) != values.end()) {
          return std::string();
        }
        return "expected " + list + Got(input);
      },
      list);
}

CLI::Validator NumberIn(double lo, double hi) {
  const std::string range = Readable(lo) + " to " + Readable(hi);
  return CLI::Validator(
      [lo, hi, range](std::string& input) {
        double v = 0;
        if (ParseAll(input, &v) && std::isfinite(v) && v >= lo && v <= hi) return std::string();
        return "expected a number from " + range + Got(input);
      },
      "number, " + range);
}

}  // namespace guidesim
