#include "yaml_reader.hpp"

#include <algorithm>
#include <numeric>

#include "armap/config/rig_config.hpp"
#include "scalar_text.hpp"

namespace armap::config::detail {
namespace {

// yaml-cpp marks are 0-based and -1 when unknown.
int line_of(const YAML::Mark& mark) { return std::max(mark.line, 0) + 1; }

// yaml-cpp tags plain scalars "?" and quoted ones "!"; numbers must be plain, so that "6699" in
// quotes is a string here exactly as it is for every other YAML reader.
bool is_plain_scalar(const YAML::Node& node) { return node.IsScalar() && node.Tag() == "?"; }

std::string quote_for_message(std::string_view text) {
  constexpr std::size_t kMaxShown = 60;
  std::string shown(text.substr(0, kMaxShown));
  if (text.size() > kMaxShown) shown += "...";
  return "\"" + shown + "\"";
}

template <class T>
std::string join(const std::vector<T>& items, std::string_view separator) {
  std::string out;
  for (const auto& item : items) {
    if (!out.empty()) out += separator;
    out += item;
  }
  return out;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// ReadContext

void ReadContext::fail(int line, std::string_view path, std::string_view message) const {
  throw RigConfigError(source_ + ":" + std::to_string(line) + ": " + std::string(path.empty() ? "(top level)" : path) +
                       ": " + std::string(message));
}

YAML::Node parse_document(const std::string& text, const ReadContext& context) {
  std::vector<YAML::Node> documents;
  try {
    documents = YAML::LoadAll(text);
  } catch (const YAML::Exception& e) {
    throw RigConfigError(context.source() + ":" + std::to_string(line_of(e.mark)) + ": YAML syntax error: " + e.msg +
                         " (column " + std::to_string(std::max(e.mark.column, 0) + 1) + ")");
  }
  if (documents.empty()) return YAML::Node(YAML::NodeType::Null);
  if (documents.size() > 1) {
    // yaml-cpp's Load() would silently drop everything after the first "---".
    context.fail(line_of(documents[1].Mark()), "", "expected one YAML document, got a second one here");
  }
  return documents.front();
}

// ---------------------------------------------------------------------------------------------
// NodeReader

NodeReader::NodeReader(YAML::Node node, std::string path, int line, ReadContext& context)
    : node_(std::move(node)), path_(std::move(path)), line_(line), context_(&context) {}

NodeReader NodeReader::absent(std::string path, int line, ReadContext& context) {
  NodeReader reader(YAML::Node(), std::move(path), line, context);
  reader.present_ = false;
  return reader;
}

void NodeReader::throw_if_missing_pending() const {
  if (const MapReader* map = context_->pending_missing()) throw RigConfigError(map->missing_message(true));
}

void NodeReader::fail(std::string_view expected) const {
  throw_if_missing_pending();
  context_->fail(line_, path_, "expected " + std::string(expected) + ", got " + describe());
}

void NodeReader::fail_message(std::string_view message) const {
  throw_if_missing_pending();
  context_->fail(line_, path_, message);
}

std::string NodeReader::describe() const {
  if (!present_) return "nothing";
  switch (node_.Type()) {
    case YAML::NodeType::Null:
    case YAML::NodeType::Undefined:
      return "an empty value";
    case YAML::NodeType::Map:
      return "a map";
    case YAML::NodeType::Sequence:
      return "a list";
    case YAML::NodeType::Scalar:
      break;
  }
  if (is_plain_scalar(node_)) return quote_for_message(node_.Scalar());
  return "the quoted string " + quote_for_message(node_.Scalar());
}

std::int64_t NodeReader::as_int(std::int64_t lo, std::int64_t hi, std::string_view expected) const {
  if (!present_) return lo;
  const std::string text =
      expected.empty() ? "an integer in " + std::to_string(lo) + ".." + std::to_string(hi) : std::string(expected);
  const std::optional<std::int64_t> value = is_plain_scalar(node_) ? parse_int(node_.Scalar()) : std::nullopt;
  if (!value || *value < lo || *value > hi) fail(text);
  return *value;
}

std::int64_t NodeReader::as_int_in(std::initializer_list<std::int64_t> allowed) const {
  if (!present_) return *allowed.begin();
  const std::optional<std::int64_t> value = is_plain_scalar(node_) ? parse_int(node_.Scalar()) : std::nullopt;
  if (!value || std::find(allowed.begin(), allowed.end(), *value) == allowed.end()) {
    std::vector<std::string> names;
    for (std::int64_t a : allowed) names.push_back(std::to_string(a));
    fail("one of " + join(names, ", "));
  }
  return *value;
}

double NodeReader::as_double(double lo, double hi) const {
  if (!present_) return lo;
  const std::optional<double> value = is_plain_scalar(node_) ? parse_double(node_.Scalar()) : std::nullopt;
  if (!value || *value < lo || *value > hi) fail("a number in " + format_number(lo) + ".." + format_number(hi));
  return *value;
}

double NodeReader::as_double() const {
  if (!present_) return 0.0;
  const std::optional<double> value = is_plain_scalar(node_) ? parse_double(node_.Scalar()) : std::nullopt;
  if (!value) fail("a finite number");
  return *value;
}

bool NodeReader::as_bool() const {
  if (!present_) return false;
  if (is_plain_scalar(node_) && (node_.Scalar() == "true" || node_.Scalar() == "false")) {
    return node_.Scalar() == "true";
  }
  fail("true or false");
}

std::string NodeReader::as_string() const {
  if (!present_) return {};
  if (!node_.IsScalar() || node_.Scalar().empty()) fail("a non-empty string");
  return node_.Scalar();
}

std::string NodeReader::as_one_of(std::initializer_list<std::string_view> allowed) const {
  if (!present_) return std::string(*allowed.begin());
  if (node_.IsScalar() && std::find(allowed.begin(), allowed.end(), node_.Scalar()) != allowed.end()) {
    return node_.Scalar();
  }
  std::vector<std::string> names;
  for (std::string_view a : allowed) names.emplace_back(a);
  fail(names.size() == 1 ? names.front() : "one of " + join(names, " | "));
}

std::vector<NodeReader> NodeReader::as_list(std::size_t min_items, std::size_t max_items, std::string_view what) const {
  if (!present_) return {};
  const std::string count = min_items == max_items ? std::to_string(min_items)
                                                   : std::to_string(min_items) + " to " + std::to_string(max_items);
  if (!node_.IsSequence()) fail("a list of " + count + " " + std::string(what));
  if (node_.size() < min_items || node_.size() > max_items) {
    fail_message("expected a list of " + count + " " + std::string(what) + ", got " + std::to_string(node_.size()) +
                 (node_.size() == 1 ? " item" : " items"));
  }
  std::vector<NodeReader> items;
  items.reserve(node_.size());
  for (std::size_t i = 0; i < node_.size(); ++i) {
    const YAML::Node item = node_[i];
    // An empty item ("- ") has the mark of whatever follows it; the list's line is closer.
    const int line = item.IsNull() ? line_ : line_of(item.Mark());
    items.emplace_back(item, path_ + "[" + std::to_string(i) + "]", line, *context_);
  }
  return items;
}

std::vector<double> NodeReader::as_numbers(std::size_t count, double lo, double hi, std::string_view what) const {
  std::vector<double> values(count, 0.0);
  if (!present_) return values;
  const std::vector<NodeReader> items = as_list(count, count, what);
  for (std::size_t i = 0; i < count; ++i) values[i] = items[i].as_double(lo, hi);
  return values;
}

MapReader NodeReader::open_map() const {
  if (present_ && !node_.IsMap()) fail("a map");
  return MapReader(*this);
}

// ---------------------------------------------------------------------------------------------
// MapReader

MapReader::MapReader(const NodeReader& self) : self_(self) {
  if (!self_.present()) return;
  for (auto it = self_.node().begin(); it != self_.node().end(); ++it) {
    const YAML::Node key = it->first;  // a copy: the iterator yields a temporary pair
    const int key_line = line_of(key.Mark());
    if (!key.IsScalar()) {
      self_.context().fail(key_line, self_.path(), "expected plain keys in this map, got a complex key");
    }
    // yaml-cpp keeps both entries of a repeated key and lookups see only the first; a repeat in a
    // hand-edited rig file is a mistake either way.
    for (const Entry& earlier : entries_) {
      if (earlier.key == key.Scalar()) {
        self_.context().fail(key_line, child_path(key.Scalar()),
                             "duplicate key (first given at line " + std::to_string(earlier.key_line) + ")");
      }
    }
    entries_.push_back({key.Scalar(), it->second, key_line, false});
  }
}

std::string MapReader::child_path(std::string_view key) const {
  return self_.path().empty() ? std::string(key) : self_.path() + "." + std::string(key);
}

NodeReader MapReader::required(std::string_view key) {
  requested_.emplace_back(key);
  if (!self_.present()) return NodeReader::absent(child_path(key), line(), self_.context());
  for (Entry& entry : entries_) {
    if (entry.key != key) continue;
    entry.consumed = true;
    // An empty value ("rpm:") is marked where the next token starts, often the next line.
    const int line = entry.value.IsNull() ? entry.key_line : line_of(entry.value.Mark());
    return NodeReader(entry.value, child_path(key), line, self_.context());
  }
  if (!missing_key_) {
    missing_key_ = std::string(key);
    self_.context().note_missing(this);
  }
  return NodeReader::absent(child_path(key), line(), self_.context());
}

NodeReader MapReader::optional(std::string_view key) {
  requested_.emplace_back(key);
  if (self_.present()) {
    for (Entry& entry : entries_) {
      if (entry.key != key) continue;
      entry.consumed = true;
      const int line = entry.value.IsNull() ? entry.key_line : line_of(entry.value.Mark());
      return NodeReader(entry.value, child_path(key), line, self_.context());
    }
  }
  return NodeReader::absent(child_path(key), line(), self_.context());
}

void MapReader::forbid(std::string_view key, std::string_view why) const {
  for (const Entry& entry : entries_) {
    if (entry.key == key) self_.context().fail(entry.key_line, child_path(key), why);
  }
}

void MapReader::finish() {
  if (!self_.present()) return;
  for (const Entry& entry : entries_) {
    if (entry.consumed) continue;
    std::string message = "unknown key";
    const std::string* nearest = nullptr;
    std::size_t best = 3;  // suggest only within edit distance 2: further away it is rarely a typo
    for (const std::string& known : requested_) {
      const std::size_t d = edit_distance(entry.key, known);
      if (d < best) {
        best = d;
        nearest = &known;
      }
    }
    if (nearest) {
      message += ", did you mean \"" + *nearest + "\"?";
    } else {
      message += " (known keys here: " + join(requested_, ", ") + ")";
    }
    self_.context().fail(entry.key_line, child_path(entry.key), message);
  }
  if (missing_key_) throw RigConfigError(missing_message(false));
}

std::string MapReader::missing_message(bool early) const {
  std::string message =
      self_.context().source() + ":" + std::to_string(line()) + ": " + child_path(*missing_key_) + ": missing key";
  if (early) {
    for (const Entry& entry : entries_) {
      if (!entry.consumed && edit_distance(entry.key, *missing_key_) <= 2) {
        message += " (is \"" + entry.key + "\" at line " + std::to_string(entry.key_line) + " a misspelling?)";
        break;
      }
    }
  }
  return message;
}

// ---------------------------------------------------------------------------------------------
// UniqueValues

void UniqueValues::claim(const NodeReader& where, const std::string& value) {
  if (!where.present()) return;
  for (const Seen& seen : seen_) {
    if (seen.value == value) {
      where.fail_message("expected a unique " + what_ + ", but " + value + " is already used by " + seen.path +
                         " at line " + std::to_string(seen.line));
    }
  }
  seen_.push_back({value, where.path(), where.line()});
}

std::size_t edit_distance(std::string_view a, std::string_view b) {
  // One row of the classic dynamic programme; keys are short.
  std::vector<std::size_t> row(b.size() + 1);
  std::iota(row.begin(), row.end(), std::size_t{0});
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t substitute = diagonal + (a[i - 1] == b[j - 1] ? 0 : 1);
      diagonal = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, substitute});
    }
  }
  return row[b.size()];
}

}  // namespace armap::config::detail
