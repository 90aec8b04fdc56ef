#pragma once
// Private to lib/scene: typed, strict reading of yaml-cpp nodes with error reporting.
// Every value read goes through here so that every message has the same shape:
//   `PREFIX: PATH must be ... (got X)`, at the 1-based line and column of the value.
// PREFIX names the item (`body 'ball'`, `lights[1]`), PATH the key inside it
// (`shape.sphere.radius`); either may be empty.
#include <yaml-cpp/yaml.h>

#include <limits>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/diagnostics.h"
#include "math/types.h"
#include "scene/model.h"

namespace guidesim::scene_internal {

// ---- limits of the reader (docs/scene-format.md lists them) ------------------------------

// The largest scene file LoadScene reads.
inline constexpr long long kMaxSceneBytes = 64LL * 1024 * 1024;  // 64 MiB
// The deepest nesting of lists and maps.
inline constexpr int kMaxNestingDepth = 64;
// The number of values (scalars, lists and maps) in the document. yaml-cpp spends about
// 500 bytes on each; 200000 materials are 1.4 million.
inline constexpr long long kMaxNodes = 2000000;
// The number of nodes that aliases (*name) may add to the document when expanded, in total.
inline constexpr long long kMaxAliasExpansion = 1000000;
// How far yaml-cpp's scanner may read past the last value it produced. It holds everything
// it reads ahead as tokens (~100 bytes of memory per byte of text): one item of a flow list
// `[ ... ]` is read whole before any of it is produced, as is one scalar.
inline constexpr long long kMaxLookaheadBytes = 1024 * 1024;  // 1 MiB
// Messages longer than this are cut (they echo names from the file, which may be huge).
inline constexpr int kMaxMessageBytes = 2048;
// Did-you-mean hints stop after this many characters compared (a file with a huge number of
// unknown names still reads in linear time; its later errors just have no hint).
inline constexpr long long kMaxSuggestionWork = 50000000;

// ---- text --------------------------------------------------------------------------------

// `s` with every control character, DEL and byte of invalid UTF-8 written as \xNN (and \n,
// \t, \r), so that a message never carries raw bytes from the file to the terminal.
std::string EscapeText(std::string_view s);
// True when `s` is valid UTF-8 with no control characters (tab included) and no DEL.
bool IsCleanText(std::string_view s);

// Parses the one YAML document of `text` safely: bounded time and memory for any input
// (the parser cannot loop on a stray ',', nesting is limited to kMaxNestingDepth, the values
// to kMaxNodes, the scanner's lookahead to kMaxLookaheadBytes, an alias cannot refer to the
// node it is in, aliases expand to at most kMaxAliasExpansion nodes), refusing text that is
// not UTF-8 (NUL bytes, control characters), several documents and unterminated quotes.
// Returns the root node (Null for an empty file, with `empty` set), or the one error.
struct ParsedText {
  YAML::Node root;
  bool empty = false;
  std::optional<Diagnostic> error;
};
// The limits ParseYaml applies (tests use smaller ones).
struct ParseLimits {
  long long max_nodes = kMaxNodes;
  long long max_lookahead_bytes = kMaxLookaheadBytes;
};
ParsedText ParseYaml(const std::string& text, const std::string& file,
                     const ParseLimits& limits = {});

// One value of the file and how messages name it.
// Never assign a YAML::Node (or a Val, which holds one): yaml-cpp's Node has reference
// semantics and its copy assignment rebinds the data of the node assigned to, changing the
// document (a vector erase that moves Vals corrupted the values of the following keys).
// Val is therefore copy-constructible only.
struct Val {
  Val() = default;
  Val(const Val&) = default;
  Val& operator=(const Val&) = delete;
  Val& operator=(Val&&) = delete;
  Val(YAML::Node n, FileLoc l, std::string pre, std::string p)
      : node(std::move(n)), loc(std::move(l)), prefix(std::move(pre)), path(std::move(p)) {}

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
// min(EditDistance(a, b), limit + 1), in O(min(|a|, |b|) * limit) time.
int EditDistanceAtMost(std::string_view a, std::string_view b, int limit);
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
  // Suggest / DidYouMean within the reader's budget (kMaxSuggestionWork).
  std::string Suggest(std::string_view word, const std::vector<std::string>& candidates);
  std::string DidYouMean(std::string_view word, const std::vector<std::string>& candidates);
  // "#rrggbb" or [r, g, b] with components in [0, 1].
  bool ColorValue(const Val& v, Color& out);
  // The items of a list (reports and returns nullopt when `v` is not a list).
  std::optional<std::vector<Val>> List(const Val& v);

  // Everything reported so far, sorted by position in the file (stable).
  std::vector<Diagnostic> TakeSorted();
  bool HasErrors() const { return !errors_.empty(); }
  // The number of errors reported so far (to tell whether a part of the file had any).
  size_t ErrorCount() const { return errors_.size(); }

 private:
  std::string file_;
  const std::string& source_;
  std::vector<Diagnostic> errors_;
  long long suggestion_work_ = 0;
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
  // Every key seen (known or not) -> the line of its first occurrence, for duplicates.
  std::map<std::string, int, std::less<>> seen_;
  // Known keys -> their index in entries_.
  std::map<std::string, size_t, std::less<>> index_;
  // Known keys offered as "did you mean": not reported again as missing.
  std::vector<std::string> suggested_;
};

}  // namespace guidesim::scene_internal
