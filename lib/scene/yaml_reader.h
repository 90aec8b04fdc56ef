#pragma once
// Private to lib/scene: typed, strict reading of yaml-cpp nodes with error reporting.
// Every value read goes through here so that every message has the same shape:
//   `PREFIX: PATH must be ... (got X)`, at the 1-based line and column of the value.
// PREFIX names the item (`body 'ball'`, `lights[1]`), PATH the key inside it
// (`shape.sphere.radius`); either may be empty.
#include <yaml-cpp/yaml.h>

#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/diagnostics.h"
#include "math/types.h"
#include "scene/model.h"

namespace guidesim::scene_internal {

// One value of the file and how messages name it.
struct Val {
  YAML::Node node;
  FileLoc loc;          // the value's node, or its key when the value is empty
  std::string prefix;   // the item, e.g. "body 'ball'"; empty at top level
  std::string path;     // the key path inside the item, e.g. "shape.sphere.radius"

  // "body 'ball': shape.sphere.radius", "render.width", "body 'ball'".
  std::string Label() const;
  // The value under `key` / at list index `i` (path and location filled in).
  Val Child(std::string_view key, const YAML::Node& key_node, const YAML::Node& value) const;
  Val Item(size_t i, const YAML::Node& value) const;
  // A copy naming a different item, with the path restarting at the item.
  Val AsItem(std::string new_prefix) const;
};

// An interval of allowed numbers; infinite ends are open.
struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = true;
  bool hi_open = true;

  static Range Positive() { return {0, Inf(), true, true}; }
  static Range NonNegative() { return {0, Inf(), false, true}; }
  static Range Closed(double a, double b) { return {a, b, false, false}; }
  static Range Interval(double a, double b, bool a_open, bool b_open) {
    return {a, b, a_open, b_open};
  }
  bool Contains(double x) const;
  std::string Describe() const;  // "> 0", ">= 0", "in [0, 1)"
  static double Inf() { return std::numeric_limits<double>::infinity(); }
};

// Levenshtein distance (for "did you mean" suggestions).
int EditDistance(std::string_view a, std::string_view b);
// The candidate within edit distance 2 of `word`, or empty.
std::string Suggest(std::string_view word, const std::vector<std::string>& candidates);
// " (did you mean 'x'?)" or "".
std::string DidYouMean(std::string_view word, const std::vector<std::string>& candidates);

class Reader {
 public:
  Reader(std::string file, const std::string& source) : file_(std::move(file)), source_(source) {}

  const std::string& file() const { return file_; }
  FileLoc Loc(const YAML::Mark& mark) const;
  FileLoc Loc(const YAML::Node& node) const { return Loc(node.Mark()); }
  // The root of the document as a Val.
  Val Root(const YAML::Node& root) const;

  // `LABEL TEXT` at the value.
  void Error(const Val& v, const std::string& text);
  // `PREFIX: TEXT` at `loc` (for errors about keys of the item `item`).
  void ErrorInItem(const Val& item, const FileLoc& loc, const std::string& text);
  void ErrorAt(const FileLoc& loc, std::string message);

  // How a value appears in "(got X)": the scalar text, "\"text\"" when quoted, "nothing",
  // "a list" or "a map".
  std::string Describe(const YAML::Node& node) const;
  bool IsQuoted(const YAML::Node& node) const;

  // Typed readers: on success store the value and return true; otherwise report and
  // return false leaving `out` untouched.
  bool Number(const Val& v, double& out);
  bool Number(const Val& v, double& out, const Range& range);
  bool Integer(const Val& v, int& out);
  bool Bool(const Val& v, bool& out);
  // A non-empty scalar; `what` names it in the message ("must be a name (got a list)").
  bool String(const Val& v, std::string& out, const char* what = "a name");
  // A plain (or quoted) scalar that must be one of `choices`; returns its index or -1.
  int Choice(const Val& v, const std::vector<std::string>& choices);
  // Exactly 3 finite numbers; each component checked against `component` when given.
  bool Vector(const Val& v, Vec3& out, const Range* component = nullptr);
  // A non-zero vector, normalised.
  bool Direction(const Val& v, Vec3& out);
  // "#rrggbb" or [r, g, b] with components in [0, 1].
  bool ColorValue(const Val& v, Color& out);
  // The items of a list (reports and returns nullopt when `v` is not a list).
  std::optional<std::vector<Val>> List(const Val& v);

  // Everything reported so far, sorted by position in the file (stable).
  std::vector<Diagnostic> TakeSorted();
  bool HasErrors() const { return !errors_.empty(); }

 private:
  std::string file_;
  const std::string& source_;
  std::vector<Diagnostic> errors_;
};

// A map value with a fixed set of allowed keys. The constructor reports a value that is not
// a map, unknown keys (with a suggestion), and duplicate keys (at the second one).
class MapView {
 public:
  struct Entry {
    std::string key;
    FileLoc key_loc;
    Val value;
  };
  // `keys` empty and `any_key` set: every key is allowed (e.g. material names).
  MapView(Reader& r, const Val& v, std::vector<std::string> keys, bool any_key = false);

  bool ok() const { return ok_; }
  bool had_unknown_key() const { return had_unknown_; }
  const Val& self() const { return self_; }
  // First occurrence of each key, in file order.
  const std::vector<Entry>& entries() const { return entries_; }
  const Entry* Find(std::string_view key) const;
  std::optional<Val> Get(std::string_view key) const;
  // Like Get, reporting `missing required key 'PATH.key'` at the map when absent.
  std::optional<Val> Require(std::string_view key);
  // `path.key` for messages about a key of this map.
  std::string KeyPath(std::string_view key) const;

 private:
  Reader& r_;
  Val self_;
  bool ok_ = false;
  bool had_unknown_ = false;
  std::vector<Entry> entries_;
  // Known keys offered as "did you mean": not reported again as missing.
  std::vector<std::string> suggested_;
};

// A quoted scalar that runs to the end of the file (yaml-cpp 0.7 accepts it silently):
// returns the position of its opening quote.
std::optional<YAML::Mark> FindUnterminatedQuote(const YAML::Node& root, const std::string& source);

}  // namespace guidesim::scene_internal
