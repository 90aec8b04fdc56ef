#include "scene/yaml_reader.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <sstream>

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
  Val c;
  c.node = value;
  const YAML::Mark mark = value.IsNull() ? key_node.Mark() : value.Mark();
  c.loc = FileLoc{loc.file, mark.line >= 0 ? mark.line + 1 : 0,
                  mark.column >= 0 ? mark.column + 1 : 0};
  c.prefix = prefix;
  c.path = path.empty() ? std::string(key) : path + "." + std::string(key);
  return c;
}

Val Val::Item(size_t i, const YAML::Node& value) const {
  Val c;
  c.node = value;
  const YAML::Mark mark = value.Mark();
  c.loc = mark.line >= 0 ? FileLoc{loc.file, mark.line + 1, mark.column + 1} : loc;
  c.prefix = prefix;
  c.path = path + "[" + std::to_string(i) + "]";
  return c;
}

Val Val::AsItem(std::string new_prefix) const {
  Val c = *this;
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

std::string Suggest(std::string_view word, const std::vector<std::string>& candidates) {
  std::string best;
  int best_d = 3;
  for (const auto& c : candidates) {
    const int d = EditDistance(word, c);
    // A suggestion must keep part of the word: "ab" is not a misspelling of "up".
    if (d < best_d && d < static_cast<int>(word.size())) {
      best_d = d;
      best = c;
    }
  }
  return best;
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
  Val v;
  v.node = root;
  v.loc = Loc(root);
  if (v.loc.line == 0) v.loc = FileLoc{file_, 1, 1};
  return v;
}

void Reader::Error(const Val& v, const std::string& text) {
  const std::string label = v.Label();
  ErrorAt(v.loc, label.empty() ? text : label + " " + text);
}

void Reader::ErrorInItem(const Val& item, const FileLoc& loc, const std::string& text) {
  ErrorAt(loc, item.prefix.empty() ? text : item.prefix + ": " + text);
}

void Reader::ErrorAt(const FileLoc& loc, std::string message) {
  errors_.push_back(Diagnostic{loc, std::move(message)});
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
  if (text.size() > 40) text = text.substr(0, 37) + "...";
  for (char& c : text) {
    if (c == '\n') c = ' ';
  }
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
  for (const auto& kv : v.node) {
    const FileLoc key_loc = r.Loc(kv.first);
    if (!kv.first.IsScalar()) {
      r.ErrorInItem(v, key_loc, "keys must be plain names (got " + r.Describe(kv.first) + ")");
      had_unknown_ = true;
      continue;
    }
    const std::string key = kv.first.Scalar();
    if (const Entry* first = Find(key)) {
      r.ErrorInItem(v, key_loc,
                    "duplicate key '" + KeyPath(key) + "' (first at line " +
                        std::to_string(first->key_loc.line) + ")");
      continue;
    }
    if (!any_key && std::find(keys.begin(), keys.end(), key) == keys.end()) {
      const std::string suggestion = Suggest(key, keys);
      r.ErrorInItem(v, key_loc,
                    "unknown key '" + KeyPath(key) + "'" +
                        (suggestion.empty() ? "" : " (did you mean '" + suggestion + "'?)"));
      if (!suggestion.empty()) suggested_.push_back(suggestion);
      had_unknown_ = true;
      // Remembered so that a repeated unknown key is reported once as unknown, then as duplicate.
    }
    entries_.push_back(Entry{key, key_loc, v.Child(key, kv.first, kv.second)});
  }
  if (!any_key) {
    // Unknown keys are reported; only the known ones are visible to the caller.
    std::erase_if(entries_, [&](const Entry& e) {
      return std::find(keys.begin(), keys.end(), e.key) == keys.end();
    });
  }
}

const MapView::Entry* MapView::Find(std::string_view key) const {
  for (const auto& e : entries_) {
    if (e.key == key) return &e;
  }
  return nullptr;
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

// ---- unterminated quotes ---------------------------------------------------------------

namespace {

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

void FindUnterminated(const YAML::Node& n, const std::string& source,
                      std::optional<YAML::Mark>& found) {
  if (found) return;
  if (n.IsScalar()) {
    const YAML::Mark m = n.Mark();
    if (n.Tag() == "!" && m.pos >= 0 && static_cast<size_t>(m.pos) < source.size()) {
      const char c = source[static_cast<size_t>(m.pos)];
      if ((c == '"' || c == '\'') && QuoteRunsToEnd(source, static_cast<size_t>(m.pos))) {
        found = m;
      }
    }
  } else if (n.IsSequence()) {
    for (const auto& item : n) FindUnterminated(item, source, found);
  } else if (n.IsMap()) {
    for (const auto& kv : n) {
      FindUnterminated(kv.first, source, found);
      FindUnterminated(kv.second, source, found);
    }
  }
}

}  // namespace

std::optional<YAML::Mark> FindUnterminatedQuote(const YAML::Node& root,
                                                const std::string& source) {
  std::optional<YAML::Mark> found;
  FindUnterminated(root, source, found);
  return found;
}

}  // namespace guidesim::scene_internal
