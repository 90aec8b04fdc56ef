#include "scene/yaml_reader.h"

#include <yaml-cpp/anchor.h>
#include <yaml-cpp/eventhandler.h>

#include <algorithm>
#include <charconv>
#include <cstdint>
#include <cmath>
#include <set>
#include <sstream>
#include <streambuf>

namespace guidesim::scene_internal {
namespace {

std::string FormatNumber(double x) {
  std::ostringstream s;
  s << x;
  return s.str();
}

bool IsDigit(char c) { return c >= '0' && c <= '9'; }

// YAML 1.2 core-schema spellings of infinity and not-a-number.
bool IsNonFiniteSpelling(std::string_view s) {
  if (!s.empty() && (s[0] == '+' || s[0] == '-')) s.remove_prefix(1);
  return s == ".inf" || s == ".Inf" || s == ".INF" || s == ".nan" || s == ".NaN" || s == ".NAN";
}

// [-+]? ( digits ( . digits? )? | . digits ) ( [eE] [-+]? digits )?
bool IsDecimalSpelling(std::string_view s) {
  size_t i = 0;
  const size_t n = s.size();
  if (i < n && (s[i] == '+' || s[i] == '-')) ++i;
  size_t digits = 0;
  while (i < n && IsDigit(s[i])) ++i, ++digits;
  if (i < n && s[i] == '.') {
    ++i;
    while (i < n && IsDigit(s[i])) ++i, ++digits;
  }
  if (digits == 0) return false;
  if (i < n && (s[i] == 'e' || s[i] == 'E')) {
    ++i;
    if (i < n && (s[i] == '+' || s[i] == '-')) ++i;
    size_t exp_digits = 0;
    while (i < n && IsDigit(s[i])) ++i, ++exp_digits;
    if (exp_digits == 0) return false;
  }
  return i == n;
}

// The power of ten of the first non-zero digit of a decimal spelling (IsDecimalSpelling),
// e.g. 2 for "123.4", -3 for "0.00123", -400 for "1e-400"; 0 when every digit is zero.
long long DecimalExponent(std::string_view s) {
  size_t i = 0;
  if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
  long long int_digits = 0;  // significant digits before the point
  long long leading_zeros = 0;  // zeros after the point before the first non-zero digit
  bool nonzero = false;
  for (; i < s.size() && IsDigit(s[i]); ++i) {
    if (nonzero || s[i] != '0') {
      nonzero = true;
      ++int_digits;
    }
  }
  if (i < s.size() && s[i] == '.') {
    for (++i; i < s.size() && IsDigit(s[i]); ++i) {
      if (nonzero) continue;
      if (s[i] == '0') {
        ++leading_zeros;
      } else {
        nonzero = true;
      }
    }
  }
  if (!nonzero) return 0;
  long long exp = 0;
  if (i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
    ++i;
    bool neg = false;
    if (i < s.size() && (s[i] == '+' || s[i] == '-')) neg = s[i++] == '-';
    for (; i < s.size() && IsDigit(s[i]); ++i) {
      exp = std::min<long long>(exp * 10 + (s[i] - '0'), 1000000000LL);
    }
    if (neg) exp = -exp;
  }
  return exp + (int_digits > 0 ? int_digits - 1 : -(leading_zeros + 1));
}

bool IsIntegerSpelling(std::string_view s) {
  size_t i = 0;
  if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
  if (i == s.size()) return false;
  for (; i < s.size(); ++i) {
    if (!IsDigit(s[i])) return false;
  }
  return true;
}

int HexDigit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

std::string JoinChoices(const std::vector<std::string>& choices) {
  std::string out;
  for (size_t i = 0; i < choices.size(); ++i) {
    if (i > 0) out += (i + 1 == choices.size()) ? " or " : ", ";
    out += choices[i];
  }
  return out;
}

}  // namespace

// ---- Val -------------------------------------------------------------------------------

std::string Val::Label() const {
  if (prefix.empty()) return path;
  if (path.empty()) return prefix;
  return prefix + ": " + path;
}

Val Val::Child(std::string_view key, const YAML::Node& key_node, const YAML::Node& value) const {
  const YAML::Mark mark = value.IsNull() ? key_node.Mark() : value.Mark();
  return Val(value,
             FileLoc{loc.file, mark.line >= 0 ? mark.line + 1 : 0,
                     mark.column >= 0 ? mark.column + 1 : 0},
             prefix, path.empty() ? std::string(key) : path + "." + std::string(key));
}

Val Val::Item(size_t i, const YAML::Node& value) const {
  const YAML::Mark mark = value.Mark();
  return Val(value, mark.line >= 0 ? FileLoc{loc.file, mark.line + 1, mark.column + 1} : loc,
             prefix, path + "[" + std::to_string(i) + "]");
}

Val Val::AsItem(std::string new_prefix) const {
  Val c(*this);
  c.prefix = std::move(new_prefix);
  c.path.clear();
  return c;
}

// ---- Range -----------------------------------------------------------------------------

bool Range::Contains(double x) const {
  if (lo_open ? !(x > lo) : !(x >= lo)) return false;
  if (hi_open ? !(x < hi) : !(x <= hi)) return false;
  return true;
}

std::string Range::Describe() const {
  if (std::isinf(hi)) return (lo_open ? "> " : ">= ") + FormatNumber(lo);
  if (std::isinf(lo)) return (hi_open ? "< " : "<= ") + FormatNumber(hi);
  return std::string("in ") + (lo_open ? "(" : "[") + FormatNumber(lo) + ", " + FormatNumber(hi) +
         (hi_open ? ")" : "]");
}

// ---- suggestions -----------------------------------------------------------------------

int EditDistance(std::string_view a, std::string_view b) {
  std::vector<int> prev(b.size() + 1), cur(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) prev[j] = static_cast<int>(j);
  for (size_t i = 1; i <= a.size(); ++i) {
    cur[0] = static_cast<int>(i);
    for (size_t j = 1; j <= b.size(); ++j) {
      const int subst = prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, subst});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

int EditDistanceAtMost(std::string_view a, std::string_view b, int limit) {
  if (a.size() > b.size()) std::swap(a, b);
  const long long n = static_cast<long long>(a.size());
  const long long m = static_cast<long long>(b.size());
  if (m - n > limit) return limit + 1;
  // Only the diagonal band |i - j| <= limit can hold distances <= limit; cells outside it
  // count as limit + 1. Stops as soon as a whole row exceeds the limit.
  const int over = limit + 1;
  const long long w = 2LL * limit + 1;
  std::vector<int> prev(static_cast<size_t>(w), over), cur(static_cast<size_t>(w), over);
  // Row i, column j is stored at index j - i + limit.
  for (long long j = 0; j <= std::min<long long>(m, limit); ++j) {
    prev[static_cast<size_t>(j + limit)] = static_cast<int>(j);
  }
  for (long long i = 1; i <= n; ++i) {
    int row_min = over;
    for (long long k = 0; k < w; ++k) {
      const long long j = i + k - limit;
      int value = over;
      if (j == 0) {
        value = static_cast<int>(i);
      } else if (j >= 1 && j <= m) {
        // prev row: (i-1, j-1) at k, (i-1, j) at k+1; this row: (i, j-1) at k-1.
        const int subst = prev[static_cast<size_t>(k)] + (a[i - 1] == b[j - 1] ? 0 : 1);
        const int del = k + 1 < w ? prev[static_cast<size_t>(k + 1)] + 1 : over;
        const int ins = k > 0 ? cur[static_cast<size_t>(k - 1)] + 1 : over;
        value = std::min({subst, del, ins, over});
      }
      cur[static_cast<size_t>(k)] = value;
      row_min = std::min(row_min, value);
    }
    if (row_min > limit) return over;
    std::swap(prev, cur);
  }
  const long long k = m - n + limit;
  return std::min(prev[static_cast<size_t>(k)], over);
}

namespace {

// The closest candidate within distance 2 that keeps part of the word; adds the characters
// compared to `work`.
std::string SuggestCounted(std::string_view word, const std::vector<std::string>& candidates,
                           long long* work) {
  std::string best;
  int best_d = 3;
  const size_t n = word.size();
  for (const auto& c : candidates) {
    // The distance is at least the difference in length: most candidates cost nothing.
    if (c.size() + 2 < n || n + 2 < c.size()) continue;
    if (work) *work += static_cast<long long>(std::min(n, c.size())) * 5 + 1;
    const int d = EditDistanceAtMost(word, c, best_d - 1);
    // A suggestion must keep part of the word: "ab" is not a misspelling of "up".
    if (d < best_d && d < static_cast<int>(n)) {
      best_d = d;
      best = c;
      if (d == 0) break;
    }
  }
  return best;
}

}  // namespace

std::string Suggest(std::string_view word, const std::vector<std::string>& candidates) {
  return SuggestCounted(word, candidates, nullptr);
}

std::string DidYouMean(std::string_view word, const std::vector<std::string>& candidates) {
  const std::string s = Suggest(word, candidates);
  return s.empty() ? std::string() : " (did you mean '" + s + "'?)";
}

// ---- Reader ----------------------------------------------------------------------------

FileLoc Reader::Loc(const YAML::Mark& mark) const {
  if (mark.line < 0) return FileLoc{file_, 0, 0};
  return FileLoc{file_, mark.line + 1, mark.column + 1};
}

Val Reader::Root(const YAML::Node& root) const {
  FileLoc loc = Loc(root);
  if (loc.line == 0) loc = FileLoc{file_, 1, 1};
  return Val(root, loc, "", "");
}

void Reader::Error(const Val& v, const std::string& text) {
  const std::string label = v.Label();
  ErrorAt(v.loc, label.empty() ? text : label + " " + text);
}

void Reader::ErrorInItem(const Val& item, const FileLoc& loc, const std::string& text) {
  ErrorAt(loc, item.prefix.empty() ? text : item.prefix + ": " + text);
}

void Reader::ErrorAt(const FileLoc& loc, std::string message) {
  // Names and values from the file are echoed in messages: never raw control bytes, and not
  // a whole megabyte-long name.
  std::string text = EscapeText(message);
  if (text.size() > static_cast<size_t>(kMaxMessageBytes)) {
    size_t cut = static_cast<size_t>(kMaxMessageBytes) - 3;
    while (cut > 0 && (static_cast<unsigned char>(text[cut]) & 0xC0) == 0x80) --cut;
    text = text.substr(0, cut) + "...";
  }
  errors_.push_back(Diagnostic{loc, std::move(text)});
}

std::string Reader::Suggest(std::string_view word, const std::vector<std::string>& candidates) {
  if (suggestion_work_ > kMaxSuggestionWork) return std::string();
  return SuggestCounted(word, candidates, &suggestion_work_);
}

std::string Reader::DidYouMean(std::string_view word,
                               const std::vector<std::string>& candidates) {
  const std::string s = Suggest(word, candidates);
  return s.empty() ? std::string() : " (did you mean '" + s + "'?)";
}

bool Reader::IsQuoted(const YAML::Node& node) const {
  if (!node.IsScalar() || node.Tag() != "!") return false;
  return true;
}

std::string Reader::Describe(const YAML::Node& node) const {
  if (!node.IsDefined() || node.IsNull()) return "nothing";
  if (node.IsSequence()) return "a list";
  if (node.IsMap()) return "a map";
  std::string text = node.Scalar();
  if (text.size() > 40) {
    // Cut at a character boundary: never half of a UTF-8 sequence.
    size_t cut = 37;
    while (cut > 0 && (static_cast<unsigned char>(text[cut]) & 0xC0) == 0x80) --cut;
    text = text.substr(0, cut) + "...";
  }
  for (char& c : text) {
    if (c == '\n') c = ' ';
  }
  text = EscapeText(text);
  return IsQuoted(node) ? "\"" + text + "\"" : text;
}

bool Reader::Number(const Val& v, double& out) {
  const YAML::Node& n = v.node;
  if (!n.IsScalar() || IsQuoted(n)) {
    Error(v, "must be a number (got " + Describe(n) + ")");
    return false;
  }
  std::string_view s = n.Scalar();
  if (IsNonFiniteSpelling(s)) {
    Error(v, "must be a finite number (got " + Describe(n) + ")");
    return false;
  }
  if (!IsDecimalSpelling(s)) {
    Error(v, "must be a number (got " + Describe(n) + ")");
    return false;
  }
  if (s[0] == '+') s.remove_prefix(1);
  double x = 0;
  const auto res = std::from_chars(s.data(), s.data() + s.size(), x);
  if (res.ec == std::errc::result_out_of_range && DecimalExponent(s) < 0) {
    // 1e-400: too close to zero for a double, not infinite.
    Error(v, "is too close to zero for a double (got " + Describe(n) +
                 "; the smallest is about 4.9e-324): write 0 if you mean zero");
    return false;
  }
  if (res.ec != std::errc() || !std::isfinite(x)) {
    Error(v, "must be a finite number (got " + Describe(n) + ")");
    return false;
  }
  out = x;
  return true;
}

bool Reader::Number(const Val& v, double& out, const Range& range) {
  double x = 0;
  if (!Number(v, x)) return false;
  if (!range.Contains(x)) {
    Error(v, "must be " + range.Describe() + " (got " + Describe(v.node) + ")");
    return false;
  }
  out = x;
  return true;
}

bool Reader::Integer(const Val& v, int& out) {
  const YAML::Node& n = v.node;
  if (!n.IsScalar() || IsQuoted(n)) {
    Error(v, "must be an integer (got " + Describe(n) + ")");
    return false;
  }
  std::string_view s = n.Scalar();
  if (!IsIntegerSpelling(s)) {
    Error(v, "must be an integer (got " + Describe(n) + ")");
    return false;
  }
  if (s[0] == '+') s.remove_prefix(1);
  int x = 0;
  const auto res = std::from_chars(s.data(), s.data() + s.size(), x);
  if (res.ec != std::errc()) {
    Error(v, "is out of range (got " + Describe(n) + ")");
    return false;
  }
  out = x;
  return true;
}

bool Reader::Bool(const Val& v, bool& out) {
  const YAML::Node& n = v.node;
  if (n.IsScalar() && !IsQuoted(n)) {
    const std::string& s = n.Scalar();
    if (s == "true" || s == "True" || s == "TRUE") {
      out = true;
      return true;
    }
    if (s == "false" || s == "False" || s == "FALSE") {
      out = false;
      return true;
    }
  }
  Error(v, "must be true or false (got " + Describe(n) + ")");
  return false;
}

bool Reader::String(const Val& v, std::string& out, const char* what) {
  const YAML::Node& n = v.node;
  if (!n.IsScalar() || n.Scalar().empty()) {
    Error(v, std::string("must be ") + what + " (got " + Describe(n) + ")");
    return false;
  }
  if (!IsCleanText(n.Scalar())) {
    Error(v, std::string("must be ") + what +
                 " without control characters or invalid UTF-8 (got " + Describe(n) + ")");
    return false;
  }
  out = n.Scalar();
  return true;
}

int Reader::Choice(const Val& v, const std::vector<std::string>& choices) {
  const YAML::Node& n = v.node;
  if (n.IsScalar()) {
    for (size_t i = 0; i < choices.size(); ++i) {
      if (n.Scalar() == choices[i]) return static_cast<int>(i);
    }
  }
  Error(v, "must be " + JoinChoices(choices) + " (got " + Describe(n) + ")");
  return -1;
}

std::optional<std::vector<Val>> Reader::List(const Val& v) {
  if (!v.node.IsSequence()) {
    Error(v, "must be a list (got " + Describe(v.node) + ")");
    return std::nullopt;
  }
  std::vector<Val> items;
  items.reserve(v.node.size());
  size_t i = 0;
  for (const auto& item : v.node) items.push_back(v.Item(i++, item));
  return items;
}

bool Reader::Vector(const Val& v, Vec3& out, const Range* component) {
  if (!v.node.IsSequence() || v.node.size() != 3) {
    std::string got = Describe(v.node);
    if (v.node.IsSequence()) got = "a list of " + std::to_string(v.node.size());
    Error(v, "must be a list of 3 numbers [x, y, z] (got " + got + ")");
    return false;
  }
  Vec3 x;
  bool ok = true;
  size_t i = 0;
  for (const auto& item : v.node) {
    const Val c = v.Item(i, item);
    double d = 0;
    if (component ? Number(c, d, *component) : Number(c, d)) {
      x[static_cast<Eigen::Index>(i)] = d;
    } else {
      ok = false;
    }
    ++i;
  }
  if (ok) out = x;
  return ok;
}

bool Reader::Direction(const Val& v, Vec3& out) {
  Vec3 x;
  if (!Vector(v, x)) return false;
  const double len = x.norm();
  if (!(len > 1e-12) || !std::isfinite(len)) {
    Error(v, "must be a non-zero vector (got [" + FormatNumber(x.x()) + ", " + FormatNumber(x.y()) +
                 ", " + FormatNumber(x.z()) + "])");
    return false;
  }
  out = x / len;
  return true;
}

bool Reader::ColorValue(const Val& v, Color& out) {
  const YAML::Node& n = v.node;
  if (n.IsSequence()) {
    if (n.size() != 3) {
      Error(v, "must have 3 components [r, g, b] (got " + std::to_string(n.size()) + ")");
      return false;
    }
    double c[3] = {0, 0, 0};
    bool ok = true;
    size_t i = 0;
    for (const auto& item : n) {
      if (!Number(v.Item(i, item), c[i], Range::Closed(0, 1))) ok = false;
      ++i;
    }
    if (ok) out = Color{c[0], c[1], c[2]};
    return ok;
  }
  if (n.IsScalar()) {
    const std::string& s = n.Scalar();
    bool ok = s.size() == 7 && s[0] == '#';
    int d[6] = {0, 0, 0, 0, 0, 0};
    for (size_t i = 0; ok && i < 6; ++i) {
      d[i] = HexDigit(s[i + 1]);
      if (d[i] < 0) ok = false;
    }
    if (ok) {
      out = Color{(d[0] * 16 + d[1]) / 255.0, (d[2] * 16 + d[3]) / 255.0,
                  (d[4] * 16 + d[5]) / 255.0};
      return true;
    }
  }
  std::string got = Describe(n);
  // `color: #cc3333` without quotes is a YAML comment, so the value is empty.
  if (n.IsNull()) got += "; quote it, an unquoted # starts a comment";
  Error(v, "must be a colour \"#rrggbb\" or [r, g, b] (got " + got + ")");
  return false;
}

std::vector<Diagnostic> Reader::TakeSorted() {
  std::stable_sort(errors_.begin(), errors_.end(), [](const Diagnostic& a, const Diagnostic& b) {
    if (a.loc.line != b.loc.line) return a.loc.line < b.loc.line;
    return a.loc.col < b.loc.col;
  });
  return std::move(errors_);
}

// ---- MapView ---------------------------------------------------------------------------

MapView::MapView(Reader& r, const Val& v, std::vector<std::string> keys, bool any_key)
    : r_(r), self_(v) {
  if (!v.node.IsMap()) {
    r.Error(v, "must be a map (got " + r.Describe(v.node) + ")");
    return;
  }
  ok_ = true;
  const std::set<std::string, std::less<>> known(keys.begin(), keys.end());
  // Only the known keys become entries (unknown ones are reported): the list is built
  // without ever erasing, as moving a Val would assign its YAML::Node (see Val).
  for (const auto& kv : v.node) {
    const FileLoc key_loc = r.Loc(kv.first);
    if (!kv.first.IsScalar()) {
      r.ErrorInItem(v, key_loc, "keys must be plain names (got " + r.Describe(kv.first) + ")");
      had_unknown_ = true;
      continue;
    }
    const std::string& key = kv.first.Scalar();
    if (!IsCleanText(key)) {
      r.ErrorInItem(v, key_loc,
                    "keys must be text without control characters or invalid UTF-8 (got " +
                        r.Describe(kv.first) + ")");
      had_unknown_ = true;
      continue;
    }
    // A repeated unknown key is reported once as unknown, then as duplicate.
    if (auto it = seen_.find(key); it != seen_.end()) {
      r.ErrorInItem(v, key_loc,
                    "duplicate key '" + KeyPath(key) + "' (first at line " +
                        std::to_string(it->second) + ")");
      continue;
    }
    seen_.emplace(key, key_loc.line);
    if (!any_key && !known.count(key)) {
      const std::string suggestion = r.Suggest(key, keys);
      r.ErrorInItem(v, key_loc,
                    "unknown key '" + KeyPath(key) + "'" +
                        (suggestion.empty() ? "" : " (did you mean '" + suggestion + "'?)"));
      if (!suggestion.empty()) suggested_.push_back(suggestion);
      had_unknown_ = true;
      continue;
    }
    index_.emplace(key, entries_.size());
    entries_.push_back(Entry{key, key_loc, v.Child(key, kv.first, kv.second)});
  }
}

const MapView::Entry* MapView::Find(std::string_view key) const {
  const auto it = index_.find(key);
  return it == index_.end() ? nullptr : &entries_[it->second];
}

std::optional<Val> MapView::Get(std::string_view key) const {
  if (const Entry* e = Find(key)) return e->value;
  return std::nullopt;
}

std::optional<Val> MapView::Require(std::string_view key) {
  if (!ok_) return std::nullopt;
  if (const Entry* e = Find(key)) return e->value;
  // `radus: 1` was reported as "did you mean 'radius'?": that is the same mistake.
  if (std::find(suggested_.begin(), suggested_.end(), key) != suggested_.end()) return std::nullopt;
  r_.ErrorInItem(self_, self_.loc, "missing required key '" + KeyPath(key) + "'");
  return std::nullopt;
}

std::string MapView::KeyPath(std::string_view key) const {
  return self_.path.empty() ? std::string(key) : self_.path + "." + std::string(key);
}

// ---- text ------------------------------------------------------------------------------

namespace {

// The length of the valid UTF-8 sequence at s[i] and its code point, or 0 when invalid.
size_t Utf8Sequence(std::string_view s, size_t i, uint32_t& cp) {
  const auto b = [&](size_t k) { return static_cast<unsigned char>(s[k]); };
  const unsigned char c = b(i);
  if (c < 0x80) {
    cp = c;
    return 1;
  }
  size_t len = 0;
  uint32_t min = 0;
  if (c >= 0xC2 && c <= 0xDF) {
    len = 2, cp = c & 0x1Fu, min = 0x80;
  } else if (c >= 0xE0 && c <= 0xEF) {
    len = 3, cp = c & 0x0Fu, min = 0x800;
  } else if (c >= 0xF0 && c <= 0xF4) {
    len = 4, cp = c & 0x07u, min = 0x10000;
  } else {
    return 0;
  }
  if (i + len > s.size()) return 0;
  for (size_t k = 1; k < len; ++k) {
    if ((b(i + k) & 0xC0) != 0x80) return 0;
    cp = (cp << 6) | (b(i + k) & 0x3Fu);
  }
  if (cp < min || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) return 0;
  return len;
}

bool IsControl(uint32_t cp) { return cp < 0x20 || cp == 0x7F || (cp >= 0x80 && cp <= 0x9F); }

std::string Hex2(unsigned v) {
  static const char* const kHex = "0123456789abcdef";
  return std::string{kHex[(v >> 4) & 15], kHex[v & 15]};
}

}  // namespace

std::string EscapeText(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  for (size_t i = 0; i < s.size();) {
    uint32_t cp = 0;
    const size_t len = Utf8Sequence(s, i, cp);
    if (len == 0) {
      out += "\\x" + Hex2(static_cast<unsigned char>(s[i]));
      ++i;
      continue;
    }
    if (IsControl(cp)) {
      if (cp == '\n') {
        out += "\\n";
      } else if (cp == '\t') {
        out += "\\t";
      } else if (cp == '\r') {
        out += "\\r";
      } else if (cp < 0x80) {
        out += "\\x" + Hex2(cp);
      } else {
        out += "\\u00" + Hex2(cp);
      }
    } else {
      out.append(s.substr(i, len));
    }
    i += len;
  }
  return out;
}

bool IsCleanText(std::string_view s) {
  for (size_t i = 0; i < s.size();) {
    uint32_t cp = 0;
    const size_t len = Utf8Sequence(s, i, cp);
    if (len == 0 || IsControl(cp)) return false;
    i += len;
  }
  return true;
}

// ---- the guarded parse ------------------------------------------------------------------

namespace {

// Thrown out of the parser by the guard.
struct Refused {
  YAML::Mark mark;
  std::string message;
};

// A 1-based position from a byte offset (lines end at \n).
struct LineIndex {
  explicit LineIndex(const std::string& text) {
    starts.push_back(0);
    for (size_t i = 0; i < text.size(); ++i) {
      if (text[i] == '\n') starts.push_back(i + 1);
    }
  }
  FileLoc At(const std::string& file, size_t pos) const {
    const auto it = std::upper_bound(starts.begin(), starts.end(), pos);
    const size_t line = static_cast<size_t>(it - starts.begin());  // 1-based
    return FileLoc{file, static_cast<int>(line), static_cast<int>(pos - starts[line - 1] + 1)};
  }
  std::vector<size_t> starts;
};

// "not a text file" for NUL bytes, control characters and invalid UTF-8; the file's first
// such byte. UTF-16 and UTF-32 (which yaml-cpp would accept) are refused by name.
std::optional<Diagnostic> CheckText(const std::string& text, const std::string& file,
                                    const LineIndex& lines) {
  const auto starts_with = [&](std::string_view p) {
    return text.size() >= p.size() && std::string_view(text).substr(0, p.size()) == p;
  };
  using namespace std::string_view_literals;
  if (starts_with("\x00\x00\xFE\xFF"sv) || starts_with("\xFF\xFE\x00\x00"sv)) {
    return Diagnostic{FileLoc{file, 1, 1},
                      "not a text file this program reads: it is UTF-32; save it as UTF-8"};
  }
  if (starts_with("\xFE\xFF"sv) || starts_with("\xFF\xFE"sv)) {
    return Diagnostic{FileLoc{file, 1, 1},
                      "not a text file this program reads: it is UTF-16; save it as UTF-8"};
  }
  const std::string_view s(text);
  for (size_t i = 0; i < s.size();) {
    uint32_t cp = 0;
    const size_t len = Utf8Sequence(s, i, cp);
    std::string what;
    if (len == 0) {
      what = "invalid UTF-8 (byte 0x" + Hex2(static_cast<unsigned char>(s[i])) + ")";
    } else if (cp == 0) {
      what = "a NUL byte";
    } else if (IsControl(cp) && cp != '\t' && cp != '\n' && cp != '\r') {
      what = "the control character " + std::string(cp < 0x80 ? "0x" : "U+00") + Hex2(cp);
    }
    if (!what.empty()) {
      return Diagnostic{lines.At(file, i),
                        "not a text file: it contains " + what +
                            " (a scene is UTF-8 text; control characters other than tab and "
                            "line breaks may appear only as escapes in double quotes)"};
    }
    i += len;
  }
  return std::nullopt;
}

// yaml-cpp's scanner reads a whole run of nested flow collections ([[[[...) before the
// parser sees any of it (and its own depth guard only says "bad file"), so flow nesting is
// counted on the text first, skipping comments and quoted scalars. This is the fast path
// with the clear message; a run it misses (a quote that is really part of a plain scalar)
// is still stopped by the lookahead guard. Block nesting is bounded by the event guard.
std::optional<size_t> FindDeepFlow(const std::string& s) {
  int depth = 0;
  char prev = '\n';
  for (size_t i = 0; i < s.size(); ++i) {
    const char c = s[i];
    const bool after_space = prev == ' ' || prev == '\t' || prev == '\n' || prev == '\r';
    if (c == '#' && after_space) {
      while (i < s.size() && s[i] != '\n') ++i;
      prev = '\n';
      continue;
    }
    const bool token_start = after_space || prev == '[' || prev == '{' || prev == ',' ||
                             prev == ':' || prev == '-' || prev == '?';
    if ((c == '"' || c == '\'') && token_start) {
      // Skip to the closing quote (an unterminated one is found by the parser).
      size_t j = i + 1;
      for (; j < s.size(); ++j) {
        if (c == '"' && s[j] == '\\') {
          ++j;
        } else if (s[j] == c) {
          if (c == '\'' && j + 1 < s.size() && s[j + 1] == '\'') {
            ++j;
          } else {
            break;
          }
        }
      }
      i = j;
      prev = c;
      continue;
    }
    if (c == '[' || c == '{') {
      if (++depth > kMaxNestingDepth) return i;
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    }
    prev = c;
  }
  return std::nullopt;
}

// A quoted scalar that runs to the end of the file (yaml-cpp 0.7 accepts it silently).
bool QuoteRunsToEnd(const std::string& source, size_t pos) {
  const char q = source[pos];
  for (size_t i = pos + 1; i < source.size(); ++i) {
    const char c = source[i];
    if (q == '"' && c == '\\') {
      ++i;
    } else if (c == q) {
      if (q == '\'' && i + 1 < source.size() && source[i + 1] == '\'') {
        ++i;  // '' is an escaped quote inside a single-quoted scalar
      } else {
        return false;
      }
    }
  }
  return true;
}

std::string NestingMessage() {
  return "lists and maps are nested deeper than " + std::to_string(kMaxNestingDepth) +
         " levels (the limit)";
}

// Watches the events of the parser over the whole stream. Every event either consumes input
// or closes a collection, except an empty document at a token the parser cannot use (a ','
// outside brackets): yaml-cpp 0.7 then returns the same empty document forever without
// consuming it, and LoadAll collects them until memory runs out. The guard stops there, and
// also bounds nesting, refuses an alias inside its own anchor (a cycle in the node graph)
// and bounds the nodes that aliases add.
class Guard : public YAML::EventHandler {
 public:
  Guard(const std::string& source, const ParseLimits& limits)
      : source_(source), limits_(limits) {}

  int documents = 0;
  std::optional<YAML::Mark> second_document;  // the first node of document 2
  std::optional<YAML::Mark> unterminated;     // first quoted scalar running to the end
  YAML::Mark last_mark;                       // the furthest value produced so far

  void OnDocumentStart(const YAML::Mark& mark) override {
    Count(mark);
    if (mark.pos > last_mark.pos) last_mark = mark;
    // A document starts where the last one did: it consumed nothing, nor will this one.
    if (documents > 0 && mark.pos == last_document_start_) {
      throw Refused{mark, StuckMessage(mark)};
    }
    ++documents;
    last_document_start_ = mark.pos;
    node_in_document_ = false;
  }
  void OnDocumentEnd() override {}

  void OnNull(const YAML::Mark& mark, YAML::anchor_t anchor) override {
    Node(mark, anchor, 1, false);
  }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t anchor) override {
    if (anchor < open_.size() && open_[anchor]) {
      throw Refused{mark, "alias " + AliasName(mark) + " is inside the node its anchor names: "
                          "a node cannot contain itself"};
    }
    const long long size = anchor < size_.size() ? size_[anchor] : 1;
    expansion_ = std::min(expansion_ + size, kMaxAliasExpansion + 1);
    if (expansion_ > kMaxAliasExpansion) {
      throw Refused{mark, "aliases expand to more than " + std::to_string(kMaxAliasExpansion) +
                              " nodes (the limit); is this an alias bomb?"};
    }
    Node(mark, 0, size, false, /*alias=*/true);
  }
  void OnScalar(const YAML::Mark& mark, const std::string& tag, YAML::anchor_t anchor,
                const std::string& /*value*/) override {
    if (!unterminated && tag == "!" && mark.pos >= 0 &&
        static_cast<size_t>(mark.pos) < source_.size()) {
      const char c = source_[static_cast<size_t>(mark.pos)];
      if ((c == '"' || c == '\'') && QuoteRunsToEnd(source_, static_cast<size_t>(mark.pos))) {
        unterminated = mark;
      }
    }
    Node(mark, anchor, 1, false);
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string& /*tag*/, YAML::anchor_t anchor,
                       YAML::EmitterStyle::value /*style*/) override {
    Node(mark, anchor, 1, true);
  }
  void OnSequenceEnd() override { End(); }
  void OnMapStart(const YAML::Mark& mark, const std::string& /*tag*/, YAML::anchor_t anchor,
                  YAML::EmitterStyle::value /*style*/) override {
    Node(mark, anchor, 1, true);
  }
  void OnMapEnd() override { End(); }

 private:
  struct Open {
    YAML::anchor_t anchor;
    long long size;  // nodes in the collection so far, aliases expanded
  };

  // A last line of defence: every event but the few of an empty document consumes at least
  // one byte, and no construct makes more than a few events per byte.
  void Count(const YAML::Mark& mark) {
    if (++events_ > 8 * static_cast<long long>(source_.size()) + 64) {
      throw Refused{mark, "syntax error: the YAML parser stopped making progress here"};
    }
  }

  void Node(const YAML::Mark& mark, YAML::anchor_t anchor, long long size, bool collection,
            bool alias = false) {
    Count(mark);
    if (mark.pos > last_mark.pos) last_mark = mark;
    if (!alias) {  // an alias is the node of its anchor again
      if (++nodes_ > limits_.max_nodes) {
        throw Refused{mark, "the scene has more than " + std::to_string(limits_.max_nodes) +
                                " values (the limit)"};
      }
    }
    if (!node_in_document_) {
      node_in_document_ = true;
      if (documents == 2 && !second_document) second_document = mark;
    }
    if (collection) {
      if (static_cast<int>(stack_.size()) >= kMaxNestingDepth) {
        throw Refused{mark, NestingMessage()};
      }
      stack_.push_back(Open{anchor, 1});
      if (anchor != 0) SetOpen(anchor, true);
      return;
    }
    if (anchor != 0) SetSize(anchor, size);
    Add(size);
  }
  void End() {
    const Open done = stack_.back();
    stack_.pop_back();
    if (done.anchor != 0) {
      SetOpen(done.anchor, false);
      SetSize(done.anchor, done.size);
    }
    Add(done.size);
  }
  void Add(long long size) {
    if (!stack_.empty()) {
      stack_.back().size = std::min(stack_.back().size + size, kMaxAliasExpansion + 1);
    }
  }
  void SetOpen(YAML::anchor_t a, bool open) {
    if (a >= open_.size()) open_.resize(a + 1, false);
    open_[a] = open;
  }
  void SetSize(YAML::anchor_t a, long long size) {
    if (a >= size_.size()) size_.resize(a + 1, 1);
    size_[a] = size;
  }
  std::string AliasName(const YAML::Mark& mark) const {
    std::string name;
    for (size_t i = static_cast<size_t>(std::max(mark.pos, 0)); i < source_.size(); ++i) {
      const char c = source_[i];
      if (c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == ',' || c == ']' || c == '}') {
        break;
      }
      name += c;
      if (name.size() > 40) break;
    }
    return name.empty() || name[0] != '*' ? std::string("*") : name;
  }
  std::string StuckMessage(const YAML::Mark& mark) const {
    const size_t pos = static_cast<size_t>(std::max(mark.pos, 0));
    const char c = pos < source_.size() ? source_[pos] : ' ';
    if (c == ',') {
      return "syntax error: unexpected ',' outside [ ] or { } (quote a value that starts with a "
             "comma)";
    }
    return "syntax error: unexpected '" + EscapeText(std::string(1, c)) + "'";
  }

  const std::string& source_;
  const ParseLimits& limits_;
  std::vector<Open> stack_;
  std::vector<bool> open_;          // by anchor id: the anchored collection is being read
  std::vector<long long> size_;     // by anchor id: its node count, aliases expanded
  long long expansion_ = 0;         // nodes added by aliases so far
  long long events_ = 0;
  long long nodes_ = 0;
  int last_document_start_ = -1;
  bool node_in_document_ = false;
};

// The text, handed to the parser in chunks; refuses to hand out more than kMaxLookaheadBytes
// past the last value the parser produced (it would hold all of it as tokens in memory).
class LookaheadGuard : public std::streambuf {
 public:
  LookaheadGuard(const std::string& text, const Guard& guard, long long limit)
      : text_(text), guard_(guard), limit_(limit) {}

 protected:
  int_type underflow() override {
    if (gptr() < egptr()) return traits_type::to_int_type(*gptr());
    if (offset_ >= text_.size()) return traits_type::eof();
    const YAML::Mark last = guard_.last_mark;
    const long long ahead = static_cast<long long>(offset_) - std::max(last.pos, 0);
    if (ahead > limit_) {
      const std::string size = limit_ == kMaxLookaheadBytes ? std::string("1 MiB")
                                                             : std::to_string(limit_) + " bytes";
      throw Refused{last, "syntax error: more than " + size +
                              " of text after this point before the next value: one value, or "
                              "one item of a flow list [ ], is larger than " + size +
                              " (the limit); write long lists in block style, one '- ' per line"};
    }
    const size_t n = std::min(kChunk, text_.size() - offset_);
    char* begin = const_cast<char*>(text_.data()) + offset_;  // read only
    setg(begin, begin, begin + n);
    offset_ += n;
    return traits_type::to_int_type(*gptr());
  }

 private:
  static constexpr size_t kChunk = 16 * 1024;
  const std::string& text_;
  const Guard& guard_;
  long long limit_;
  size_t offset_ = 0;
};

// yaml-cpp's message, and a hint when the cause is a common one it does not name.
Diagnostic SyntaxError(const std::string& text, const std::string& file, const LineIndex& lines,
                       const YAML::Mark& mark, const std::string& msg) {
  const int line = mark.line >= 0 ? mark.line + 1 : 0;
  Diagnostic d{FileLoc{file, line, mark.line >= 0 ? mark.column + 1 : 0}, "syntax error: " + msg};
  if (d.loc.line == 0) d.loc = FileLoc{file, 1, 1};
  const size_t end_line = std::min(lines.starts.size(), static_cast<size_t>(std::max(line, 1)));
  // An unquoted colour inside { } or [ ]: `#` starts a comment, which hides the closing bracket.
  if (msg.find("flow") != std::string::npos) {
    for (size_t l = 0; l < end_line; ++l) {
      const size_t b = lines.starts[l];
      const size_t e = l + 1 < lines.starts.size() ? lines.starts[l + 1] : text.size();
      int depth = 0;
      for (size_t i = b; i < e; ++i) {
        const char c = text[i];
        if (c == '[' || c == '{') ++depth;
        if (c == '#' && i > b && (text[i - 1] == ' ' || text[i - 1] == '\t')) {
          size_t h = i + 1;
          while (h < e && HexDigit(text[h]) >= 0) ++h;
          if (depth > 0 && (h - i - 1 == 6 || h - i - 1 == 3)) {
            const std::string colour = text.substr(i, h - i);
            return Diagnostic{lines.At(file, i),
                              "syntax error: unquoted colour " + colour +
                                  " inside [ ] or { }: an unquoted # starts a comment, which "
                                  "hides the rest of the line; quote it: \"" + colour + "\""};
          }
          break;
        }
      }
    }
  }
  // A stray comma: in block style a ',' is only allowed inside a scalar.
  if (mark.pos >= 0 && static_cast<size_t>(mark.pos) < text.size() &&
      text[static_cast<size_t>(mark.pos)] == ',') {
    d.message += " (a ',' outside [ ] or { }: quote a value that starts with a comma)";
    return d;
  }
  // A tab in the indentation of the line of the error or of one before it.
  for (size_t l = end_line; msg.find("tab") == std::string::npos && l-- > 0 &&
                            l + 3 >= end_line;) {
    const size_t b = lines.starts[l];
    for (size_t i = b; i < text.size() && (text[i] == ' ' || text[i] == '\t'); ++i) {
      if (text[i] == '\t') {
        // Only indentation: a line of nothing but blanks does not count.
        size_t j = i;
        while (j < text.size() && (text[j] == ' ' || text[j] == '\t')) ++j;
        if (j < text.size() && text[j] != '\n' && text[j] != '\r' && text[j] != '#') {
          Diagnostic t{lines.At(file, i),
                       "syntax error: " + msg + " (a tab in the indentation: YAML indents with "
                       "spaces only)"};
          return t;
        }
        break;
      }
    }
  }
  return d;
}

}  // namespace

ParsedText ParseYaml(const std::string& input, const std::string& file,
                     const ParseLimits& limits) {
  ParsedText out;
  // yaml-cpp skips a UTF-8 byte order mark and counts positions after it: so do we.
  const bool bom = input.size() >= 3 && input.compare(0, 3, "\xEF\xBB\xBF") == 0;
  const std::string stripped = bom ? input.substr(3) : std::string();
  const std::string& text = bom ? stripped : input;
  const LineIndex lines(text);
  if (auto e = CheckText(text, file, lines)) {
    out.error = std::move(e);
    return out;
  }
  if (auto pos = FindDeepFlow(text)) {
    out.error = Diagnostic{lines.At(file, *pos), NestingMessage()};
    return out;
  }
  // First pass: the guard over the whole stream (counts documents, finds the problems).
  Guard guard(text, limits);
  try {
    LookaheadGuard buffer(text, guard, limits.max_lookahead_bytes);
    std::istream in(&buffer);
    in.exceptions(std::ios::badbit);  // the guard's exception reaches us, not a bad stream
    YAML::Parser parser(in);
    while (parser.HandleNextDocument(guard)) {
    }
  } catch (const Refused& e) {
    FileLoc loc{file, e.mark.line + 1, e.mark.column + 1};
    if (e.mark.line < 0) loc = FileLoc{file, 1, 1};
    out.error = Diagnostic{loc, EscapeText(e.message)};
    return out;
  } catch (const YAML::Exception& e) {
    out.error = SyntaxError(text, file, lines, e.mark, e.msg);
    out.error->message = EscapeText(out.error->message);
    return out;
  }
  if (guard.documents > 1) {
    const YAML::Mark m = guard.second_document.value_or(YAML::Mark());
    const FileLoc loc =
        m.line >= 0 ? FileLoc{file, m.line + 1, m.column + 1} : FileLoc{file, 1, 1};
    out.error = Diagnostic{loc,
                           "the scene file must hold one YAML document (found " +
                               std::to_string(guard.documents) + ", separated by ---)"};
    return out;
  }
  if (guard.unterminated) {
    const YAML::Mark m = *guard.unterminated;
    out.error = Diagnostic{FileLoc{file, m.line + 1, m.column + 1},
                           "syntax error: unterminated quoted string"};
    return out;
  }
  // Second pass: the node graph of the one document, now known to be safe to build.
  try {
    out.root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    out.error = SyntaxError(text, file, lines, e.mark, e.msg);
    out.error->message = EscapeText(out.error->message);
    return out;
  }
  out.empty = guard.documents == 0 || out.root.IsNull();
  return out;
}

}  // namespace guidesim::scene_internal
