// A small typed reader over yaml-cpp nodes that knows where each value came from.
//
// Every value is read through a NodeReader, which carries the full key path ("lidars[1].msop_port")
// and the 1-based line, so every error can read "FILE:LINE: KEY: what was expected" without the
// loader tracking positions. A MapReader records which keys the loader asked for; finish() then
// reports whatever is left as an unknown key, with the nearest known key as a suggestion. That is
// why no section of the loader lists its keys twice.
//
// Missing keys are *not* reported on the spot. A typo ("msop_prot") makes the real key missing, and
// the helpful message is the unknown-key one ("did you mean msop_port?"), which can only be given
// once the whole map has been read and every known key asked for. So required() on an absent key
// returns an "absent" reader whose conversions yield harmless placeholders (the lower bound, "",
// an empty list, zeros), and the map reports the missing key in finish(), after its unknown keys.
// Any other failure while a missing key is pending reports the missing key instead, so a
// placeholder can never surface as a bogus range or duplicate error; that early report names a
// nearby unread key as a possible misspelling, since it cannot yet know which keys are unknown.
#pragma once

#include <cstdint>
#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include <yaml-cpp/yaml.h>

namespace armap::config::detail {

// What all readers of one document share: the file name for messages and the first missing key.
class MapReader;

class ReadContext {
 public:
  explicit ReadContext(std::string source) : source_(std::move(source)) {}
  const std::string& source() const { return source_; }

  // Throws RigConfigError "SOURCE:LINE: PATH: message" (PATH "(top level)" for the root).
  [[noreturn]] void fail(int line, std::string_view path, std::string_view message) const;

  // The map holding the document's first missing key, until that map reports it. The map is
  // alive meanwhile: it reports in finish(), and a destroyed map forgets itself.
  void note_missing(const MapReader* map) {
    if (pending_missing_ == nullptr) pending_missing_ = map;
  }
  void forget_missing(const MapReader* map) {
    if (pending_missing_ == map) pending_missing_ = nullptr;
  }
  const MapReader* pending_missing() const { return pending_missing_; }

 private:
  std::string source_;
  const MapReader* pending_missing_ = nullptr;
};

// Parses `text` (one YAML document). Syntax errors become "SOURCE:LINE: YAML syntax error: ...".
// An empty document (nothing but comments) gives a Null node whose line is 1.
YAML::Node parse_document(const std::string& text, const ReadContext& context);

class NodeReader {
 public:
  // `line` is 1-based. The root reader has an empty path.
  NodeReader(YAML::Node node, std::string path, int line, ReadContext& context);
  // A key the file does not have; see the header comment.
  static NodeReader absent(std::string path, int line, ReadContext& context);

  const std::string& path() const { return path_; }
  int line() const { return line_; }
  bool present() const { return present_; }
  const YAML::Node& node() const { return node_; }
  ReadContext& context() const { return *context_; }

  // "PATH: expected <expected>, got <this value>".
  [[noreturn]] void fail(std::string_view expected) const;
  // "PATH: <message>", for errors that are not about this value's type or range.
  [[noreturn]] void fail_message(std::string_view message) const;
  // fail(expected) unless `ok`. Ignored on an absent reader: its placeholder means nothing, and
  // the missing key is reported by its map.
  void expect(bool ok, std::string_view expected) const {
    if (!ok && present_) fail(expected);
  }

  // Decimal or 0x-hex integer in [lo, hi]; `expected` replaces "an integer in lo..hi" in messages.
  std::int64_t as_int(std::int64_t lo, std::int64_t hi, std::string_view expected = {}) const;
  // Integer that must be one of `allowed` (rpm, baud rates).
  std::int64_t as_int_in(std::initializer_list<std::int64_t> allowed) const;
  // Finite number in [lo, hi].
  double as_double(double lo, double hi) const;
  // Any finite number.
  double as_double() const;
  // true / false (YAML 1.2's spelling only: yes/no/on/off are refused as ambiguous).
  bool as_bool() const;
  // Non-empty string (plain or quoted scalar).
  std::string as_string() const;
  // One of `allowed`, compared exactly.
  std::string as_one_of(std::initializer_list<std::string_view> allowed) const;
  // A list of between min_items and max_items entries; `what` names them in messages ("lenses").
  std::vector<NodeReader> as_list(std::size_t min_items, std::size_t max_items, std::string_view what) const;
  // A list of exactly `count` numbers in [lo, hi] ("[x, y, z]"); zeros when absent.
  std::vector<double> as_numbers(std::size_t count, double lo, double hi, std::string_view what) const;

  // Reads this node as a map: body(MapReader&) reads the keys, then unknown and missing keys are
  // reported. Returns what body returns.
  template <class Body>
  auto as_map(Body&& body) const;

  // Text of this value for "got ..." ("\"66000\"", "a list", "an empty value").
  std::string describe() const;

 private:
  MapReader open_map() const;
  // Fails with the pending missing key if there is one: placeholders must not cause other errors.
  void throw_if_missing_pending() const;

  YAML::Node node_;
  std::string path_;
  int line_ = 1;
  ReadContext* context_;
  bool present_ = true;
};

class MapReader {
 public:
  // `self` must hold a map, or be absent (then every key is absent and nothing is reported).
  explicit MapReader(const NodeReader& self);
  // Not copyable or movable: the ReadContext may point at it (as_map relies on guaranteed elision).
  MapReader(const MapReader&) = delete;
  MapReader& operator=(const MapReader&) = delete;
  ~MapReader() { self_.context().forget_missing(this); }

  const std::string& path() const { return self_.path(); }
  int line() const { return self_.line(); }

  // The value of `key`, or an absent reader (the map then reports the key as missing in finish()).
  NodeReader required(std::string_view key);
  // The value of `key`, or an absent reader that nobody reports: for keys with a documented
  // default (rig files written before the key existed still load). Check present() first.
  NodeReader optional(std::string_view key);
  // Fails at `key` with `why` if the map has it: for keys people write by habit but must not
  // (`quat` where rpy_deg is required).
  void forbid(std::string_view key, std::string_view why) const;
  // Reports the first key nobody asked for (with a did-you-mean), then the first missing key.
  void finish();
  // "SOURCE:LINE: PATH.key: missing key" for the first missing key; `early` (reported before the
  // whole map was read) adds a nearby unread key as a possible misspelling.
  std::string missing_message(bool early) const;

 private:
  struct Entry {
    std::string key;
    YAML::Node value;
    int key_line = 1;
    bool consumed = false;
  };
  std::string child_path(std::string_view key) const;

  NodeReader self_;
  std::vector<Entry> entries_;
  std::vector<std::string> requested_;
  std::optional<std::string> missing_key_;
};

// Values that must be distinct across the file (sensor ids, UDP ports, CAN ids), and where each
// was first seen, so a repeat names both places.
class UniqueValues {
 public:
  explicit UniqueValues(std::string what) : what_(std::move(what)) {}
  // Fails at `where` if `value` was claimed before; absent readers are ignored.
  void claim(const NodeReader& where, const std::string& value);

 private:
  struct Seen {
    std::string value;
    std::string path;
    int line;
  };
  std::string what_;
  std::vector<Seen> seen_;
};

// Levenshtein distance, for did-you-mean suggestions.
std::size_t edit_distance(std::string_view a, std::string_view b);

template <class Body>
auto NodeReader::as_map(Body&& body) const {
  MapReader map = open_map();
  if constexpr (std::is_void_v<std::invoke_result_t<Body&, MapReader&>>) {
    body(map);
    map.finish();
  } else {
    auto result = body(map);
    map.finish();
    return result;
  }
}

}  // namespace armap::config::detail
