#include "mavex/core/config.h"

#include <algorithm>
#include <charconv>
#include <climits>
#include <cstdlib>

namespace mavex {

FieldSink::~FieldSink() = default;
Rules::~Rules() = default;

std::string FormatNumber(double value) {
  char buffer[64];
  const auto [end, error] = std::to_chars(buffer, buffer + sizeof(buffer), value);
  std::string text(buffer, error == std::errc() ? end : buffer);
  if (text.find_first_of(".eEn") == std::string::npos) text += ".0";  // reads back as a number
  return text;
}

std::string FormatLimit(double value) {
  std::string text = FormatNumber(value);
  if (text.size() > 2 && text.compare(text.size() - 2, 2, ".0") == 0) text.resize(text.size() - 2);
  return text;
}

std::string ConfigSource::Where(const std::string& key_path, const YAML::Mark& mark) const {
  for (auto it = overrides.rbegin(); it != overrides.rend(); ++it) {
    const std::string& o = it->key_path;
    if (key_path == o ||
        (key_path.size() > o.size() && key_path.compare(0, o.size(), o) == 0 && key_path[o.size()] == '.')) {
      return it->text;
    }
  }
  std::string where = file.empty() ? std::string("<config>") : file.string();
  if (!mark.is_null()) where += ":" + std::to_string(mark.line + 1) + ":" + std::to_string(mark.column + 1);
  return where;
}

void Diagnostics::Add(std::string where, std::string key_path, std::string message) {
  items_.push_back(Diagnostic{std::move(where), std::move(key_path), std::move(message)});
}

namespace {
// Orders diagnostics as a reader meets them: by line and column of "file:line:column", then
// the ones without a position (overrides, whole-file problems) in the order they were found.
std::pair<long, long> Position(const std::string& where) {
  const std::size_t c = where.rfind(':');
  const std::size_t l = c == std::string::npos || c == 0 ? std::string::npos : where.rfind(':', c - 1);
  if (l == std::string::npos) return {LONG_MAX, 0};
  char* end = nullptr;
  const long line = std::strtol(where.c_str() + l + 1, &end, 10);
  if (end != where.c_str() + c) return {LONG_MAX, 0};
  const long column = std::strtol(where.c_str() + c + 1, &end, 10);
  if (*end != '\0') return {LONG_MAX, 0};
  return {line, column};
}
}  // namespace

void Diagnostics::ThrowIfAny() const {
  if (items_.empty()) return;
  std::vector<Diagnostic> sorted = items_;
  std::stable_sort(sorted.begin(), sorted.end(),
                   [](const Diagnostic& a, const Diagnostic& b) { return Position(a.where) < Position(b.where); });
  throw ConfigError(sorted);
}

namespace {
// Optimal string alignment distance (edits, with adjacent transpositions).
std::size_t EditDistance(const std::string& a, const std::string& b) {
  const std::size_t n = a.size(), m = b.size();
  std::vector<std::vector<std::size_t>> d(n + 1, std::vector<std::size_t>(m + 1));
  for (std::size_t i = 0; i <= n; ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= m; ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= n; ++i) {
    for (std::size_t j = 1; j <= m; ++j) {
      const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) {
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
      }
    }
  }
  return d[n][m];
}
}  // namespace

std::optional<std::string> DidYouMean(const std::string& word, const std::vector<std::string>& candidates) {
  std::optional<std::string> best;
  std::size_t best_distance = std::max<std::size_t>(2, word.size() / 3) + 1;
  for (const std::string& candidate : candidates) {
    const std::size_t distance = EditDistance(word, candidate);
    if (distance < best_distance) {
      best_distance = distance;
      best = candidate;
    }
  }
  return best;
}

YAML::Node Lookup(const YAML::Node& map, const std::string& key) {
  if (map.IsDefined() && map.IsMap()) {
    const YAML::Node& m = map;  // const operator[]: never inserts
    const YAML::Node child = m[key];
    if (child.IsDefined()) return child;
  }
  return YAML::Node(YAML::NodeType::Undefined);
}

std::string JoinNames(const std::vector<std::string>& names) {
  if (names.empty()) return "(none)";
  std::string text;
  for (const std::string& name : names) text += (text.empty() ? "" : ", ") + name;
  return text;
}

std::string NodeText(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return "null";
  if (node.IsScalar()) return node.Scalar();
  YAML::Emitter out;
  out << YAML::Flow << node;
  return out.c_str();
}

// ---- ReadVisitor -----------------------------------------------------------------------------

ReadVisitor::ReadVisitor(const ConfigBlock& block, Diagnostics& diagnostics)
    : block_(block), diagnostics_(diagnostics), errors_at_start_(diagnostics.size()), sink_(*this), rules_(*this) {}

void ReadVisitor::BeginField(const char* key) {
  known_.emplace_back(key);
  sink_.Disarm();
}

YAML::Node ReadVisitor::Child(const char* key) const { return Lookup(block_.node, key); }

std::string ReadVisitor::WhereKey(const char* key) const {
  const YAML::Node child = Child(key);
  return block_.source->Where(block_.KeyPath(key), child ? child.Mark() : block_.node.Mark());
}

void ReadVisitor::TypeError(const char* key, const YAML::Node& child, const std::string& described) {
  diagnostics_.Add(block_.source->Where(block_.KeyPath(key), child.Mark()), block_.KeyPath(key),
                   "expected " + described + ", got '" + NodeText(child) + "'");
}

void ReadVisitor::NoteUtilityRef(const char* key, const YAML::Node& child) {
  if (!child.IsScalar()) return;
  refs_.push_back(
      Reference{child.Scalar(), block_.KeyPath(key), block_.source->Where(block_.KeyPath(key), child.Mark())});
}

void ReadVisitor::Finish() {
  const YAML::Node& node = block_.node;
  if (!node.IsDefined() || node.IsNull()) return;
  if (!node.IsMap()) {
    diagnostics_.Add(block_.source->Where(block_.path, node.Mark()), block_.path,
                     "expected a map of parameters, got '" + NodeText(node) + "'");
    return;
  }
  std::vector<std::string> known = known_;
  known.insert(known.end(), block_.reserved.begin(), block_.reserved.end());
  std::sort(known.begin(), known.end());
  for (const auto& item : node) {
    const std::string key = item.first.Scalar();
    if (std::find(known.begin(), known.end(), key) != known.end()) continue;
    if (block_.path.empty() && !key.empty() && key[0] == '_') continue;  // top-level anchors
    std::string message = "unknown key '" + key + "'; known: " + JoinNames(known);
    if (auto guess = DidYouMean(key, known)) message += "; did you mean '" + *guess + "'?";
    diagnostics_.Add(block_.source->Where(block_.KeyPath(key), item.first.Mark()), block_.KeyPath(key), message);
  }
}

void ReadVisitor::Sink::Arm(const char* key, const YAML::Node& child, std::string described) {
  armed_ = true;
  key_ = key;
  child_.reset(child);  // reset, not =: assignment writes through yaml-cpp handles
  described_ = std::move(described);
}

void ReadVisitor::Sink::Constraint(const std::string& allowed, bool satisfied) {
  if (!armed_ || satisfied) return;
  const std::string path = owner_.block_.KeyPath(key_);
  if (child_) {
    owner_.diagnostics_.Add(owner_.block_.source->Where(path, child_.Mark()), path,
                            "expected " + described_ + " " + allowed + ", got '" + NodeText(child_) + "'");
  } else {  // the plugin's own default breaks its constraint
    owner_.diagnostics_.Add(owner_.block_.source->Where(path, owner_.block_.node.Mark()), path,
                            "the default value is not " + allowed + " (a bug of the plugin); set the key explicitly");
  }
  armed_ = false;  // one message per field
}

void ReadVisitor::Sink::Require() {
  if (!armed_ || child_) return;
  const std::string path = owner_.block_.KeyPath(key_);
  owner_.diagnostics_.Add(owner_.block_.source->Where(path, owner_.block_.node.Mark()), path,
                          std::string("missing required key '") + key_ + "' (" + described_ + ")");
  armed_ = false;
}

void ReadVisitor::BlockRules::Check(bool ok, const char* key, const std::string& message) {
  if (ok) return;
  owner_.diagnostics_.Add(owner_.WhereKey(key), owner_.block_.KeyPath(key), message);
}

// ---- SchemaVisitor ---------------------------------------------------------------------------

void SchemaVisitor::Sink::Constraint(const std::string& allowed, bool) {
  if (owner_.out_.empty()) return;
  std::string& range = owner_.out_.back().range;
  range += (range.empty() ? "" : "; ") + allowed;
}

void SchemaVisitor::Sink::Require() {
  if (!owner_.out_.empty()) owner_.out_.back().required = true;
}

}  // namespace mavex
