// An experiment config as read: parsed, checked for duplicate keys, --unset and --set applied.
#include <yaml-cpp/eventhandler.h>

#include <fstream>
#include <sstream>

#include "experiment_keys.h"
#include "mavex/sim/experiment.h"

namespace mavex {
namespace fs = std::filesystem;
using namespace experiment_keys;

namespace {

// When `new_type` differs from the plugin block's type, removes the block's keys (other than
// its type) that no earlier override set: they were the old plugin's. Says which, or "".
std::string DropOldPluginKeys(YAML::Node& block, const std::string& block_path, const YAML::Node& new_type,
                              const std::vector<ConfigSource::Override>& overrides) {
  if (!block.IsMap()) return "";
  const YAML::Node old_type = static_cast<const YAML::Node&>(block)[kTypeKey];
  if (!old_type.IsDefined() || !old_type.IsScalar() || !new_type.IsScalar() || old_type.Scalar() == new_type.Scalar())
    return "";
  std::vector<std::string> dropped;
  for (const auto& item : block) {
    const std::string key = item.first.Scalar();
    const bool overridden = std::any_of(overrides.begin(), overrides.end(), [&](const ConfigSource::Override& o) {
      return o.key_path == block_path + "." + key;
    });
    if (key != kTypeKey && !overridden) dropped.push_back(key);
  }
  for (const std::string& key : dropped) block.remove(key);
  if (dropped.empty()) return "";
  return "dropped " + block_path + "'s keys of '" + old_type.Scalar() + "' (" + JoinNames(dropped) + ")";
}

// Limits of what a config (or world) file may hold: its size, and the nodes it expands to. YAML
// aliases share nodes, so 460 bytes of nested anchors expand to a billion (18.6 s before these).
constexpr std::uintmax_t kMaxFileBytes = 4u << 20;
constexpr std::int64_t kMaxNodes = 1'000'000;

// Whether `node` expands (aliases and all) to at most kMaxNodes nodes, counting into `nodes`.
bool WithinNodeLimit(const YAML::Node& node, std::int64_t& nodes) {
  if (++nodes > kMaxNodes) return false;
  if (node.IsSequence() || node.IsMap()) {
    for (const auto& item : node) {
      if (node.IsMap() ? !WithinNodeLimit(item.second, nodes) : !WithinNodeLimit(item, nodes)) return false;
    }
  }
  return true;
}

// yaml-cpp 0.7 keeps the first of two equal keys silently: find them ourselves.
void CheckDuplicateKeys(const YAML::Node& node, const std::string& path, const ConfigSource& source,
                        Diagnostics& diagnostics) {
  if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i) {
      CheckDuplicateKeys(node[i], path + "[" + std::to_string(i) + "]", source, diagnostics);
    }
    return;
  }
  if (!node.IsMap()) return;
  std::map<std::string, YAML::Mark> seen;
  for (const auto& item : node) {
    if (!item.first.IsScalar()) {
      diagnostics.Add(source.Where(path, item.first.Mark()), path,
                      "keys must be plain words, got '" + NodeText(item.first) + "'");
      continue;
    }
    const std::string key = item.first.Scalar();
    const std::string key_path = path.empty() ? key : path + "." + key;
    const auto [it, inserted] = seen.emplace(key, item.first.Mark());
    if (!inserted) {
      diagnostics.Add(source.Where(key_path, item.first.Mark()), key_path,
                      "duplicate key '" + key + "' (first at line " + std::to_string(it->second.line + 1) +
                          "); remove one of them");
    }
    CheckDuplicateKeys(item.second, key_path, source, diagnostics);
  }
}

// Where each document of a YAML stream starts, two at most. yaml-cpp 0.7's LoadAll loops
// forever on a stray ',' (jbeder/yaml-cpp#1040, found by tests/fuzz): the parser hands out the
// same empty document again and again without consuming the token, and LoadAll keeps them all.
class DocumentStarts final : public YAML::EventHandler {
 public:
  std::vector<YAML::Mark> marks;
  void OnDocumentStart(const YAML::Mark& mark) override { marks.push_back(mark); }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t, const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}
};

std::string ReadFile(const fs::path& file) {
  std::error_code ec;
  if (!fs::exists(file, ec)) throw ConfigError(file.string() + ": cannot read the config file (no such file)");
  if (!fs::is_regular_file(file, ec))
    throw ConfigError(file.string() + ": cannot read the config file (not a regular file)");
  if (fs::file_size(file, ec) > kMaxFileBytes)
    throw ConfigError(file.string() + ": " + std::to_string(fs::file_size(file, ec)) +
                      " bytes; a config or world file " + "holds at most " + std::to_string(kMaxFileBytes >> 20) +
                      " MiB (meshes go in mesh files)");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw ConfigError(file.string() + ": cannot read the config file (permission denied?)");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

// ---- ConfigDocument --------------------------------------------------------------------------

ConfigDocument ConfigDocument::Load(const fs::path& file, const std::vector<std::string>& overrides,
                                    const std::vector<std::string>& unsets) {
  ConfigDocument document = Parse(ReadFile(file), file.string(), overrides, unsets);
  document.base_dir_ = fs::absolute(file).parent_path();
  return document;
}

ConfigDocument ConfigDocument::Parse(const std::string& yaml, const std::string& name,
                                     const std::vector<std::string>& overrides,
                                     const std::vector<std::string>& unsets) {
  ConfigDocument document;
  document.source_.file = name;
  document.base_dir_ = fs::current_path();
  Diagnostics diagnostics;
  try {
    std::istringstream stream(yaml);
    YAML::Parser parser(stream);
    DocumentStarts documents;
    while (documents.marks.size() < 2 && parser.HandleNextDocument(documents)) {
    }
    if (documents.marks.size() == 2) {
      const bool stuck = documents.marks[1].pos == documents.marks[0].pos;  // the same token again
      diagnostics.Add(document.source_.Where("", documents.marks[1]), "",
                      stuck ? "YAML syntax error: a token where a node belongs (a stray ',')"
                            : "a second YAML document ('---'): a config or world file is one document, and the rest "
                              "would be ignored");
      diagnostics.ThrowIfAny();
    }
    document.root_ = YAML::Load(yaml);
  } catch (const YAML::ParserException& e) {
    diagnostics.Add(document.source_.Where("", e.mark), "", "YAML syntax error: " + e.msg);
    diagnostics.ThrowIfAny();
  }
  if (document.root_.IsNull() || !document.root_.IsDefined()) {
    document.root_ = YAML::Node(YAML::NodeType::Map);  // an empty file is an empty config
  } else if (!document.root_.IsMap()) {
    diagnostics.Add(
        document.source_.Where("", document.root_.Mark()), "",
        "the config must be a map of blocks (seed, world, map, ...), got '" + NodeText(document.root_) + "'");
    diagnostics.ThrowIfAny();
  }
  // Before anything walks the tree: aliases share nodes, and every walk expands them.
  std::int64_t nodes = 0;
  if (!WithinNodeLimit(document.root_, nodes)) {
    diagnostics.Add(document.source_.Where("", document.root_.Mark()), "",
                    "the file expands to more than " + std::to_string(kMaxNodes) +
                        " YAML nodes (through aliases?); a config or world file holds fewer");
    diagnostics.ThrowIfAny();
  }
  CheckDuplicateKeys(document.root_, "", document.source_, document.problems_);
  document.ApplyUnsets(unsets);
  document.ApplyOverrides(overrides);
  return document;
}

void ConfigDocument::ApplyUnsets(const std::vector<std::string>& unsets) {
  for (const std::string& key_path : unsets) {
    const std::string where = "--unset " + key_path;
    YAML::Node node;
    node.reset(root_);
    std::size_t begin = 0;
    std::string walked;
    while (true) {
      const std::size_t dot = std::min(key_path.find('.', begin), key_path.size());
      const std::string key = key_path.substr(begin, dot - begin);
      const YAML::Node next = Lookup(node, key);
      if (key.empty() || !next.IsDefined()) {
        std::vector<std::string> known;
        if (node.IsMap()) {
          for (const auto& item : node) known.push_back(item.first.as<std::string>());
        }
        problems_.Add(where, key_path,
                      "the file has no key '" + key_path + "'" +
                          (known.empty() ? std::string()
                                         : "; under '" + (walked.empty() ? std::string("the root") : walked) +
                                               "' it has " + JoinNames(known)));
        break;
      }
      if (dot == key_path.size()) {
        node.remove(key);
        break;
      }
      walked += (walked.empty() ? "" : ".") + key;
      node.reset(next);
      begin = dot + 1;
    }
  }
}

void ConfigDocument::ApplyOverrides(const std::vector<std::string>& overrides) {
  Diagnostics& diagnostics = problems_;
  for (const std::string& text : overrides) {
    const std::string where = "--set " + text;
    const std::size_t equals = text.find('=');
    const std::string key_path = text.substr(0, equals);
    std::vector<std::string> keys;
    std::size_t begin = 0;
    bool well_formed = equals != std::string::npos && !key_path.empty();
    while (well_formed && begin <= key_path.size()) {
      const std::size_t dot = std::min(key_path.find('.', begin), key_path.size());
      keys.push_back(key_path.substr(begin, dot - begin));
      well_formed = !keys.back().empty();
      begin = dot + 1;
    }
    if (!well_formed) {
      diagnostics.Add(where, "", "expected KEY.PATH=VALUE, as in --set mission.start=[0,0,1,0]");
      continue;
    }
    YAML::Node value;
    try {
      value = YAML::Load(text.substr(equals + 1));
    } catch (const YAML::ParserException& e) {
      diagnostics.Add(where, key_path, "the value is not valid YAML: " + e.msg);
      continue;
    }
    std::int64_t nodes = 0;  // a value's own aliases count against the file's limit
    if (!WithinNodeLimit(value, nodes)) {
      diagnostics.Add(where, key_path,
                      "the value expands to more than " + std::to_string(kMaxNodes) + " YAML nodes (through aliases?)");
      continue;
    }
    // Walk down, creating maps; reset() rebinds a handle without writing into the tree.
    YAML::Node node;
    node.reset(root_);
    std::string walked;
    bool ok = true;
    for (std::size_t i = 0; i + 1 < keys.size() && ok; ++i) {
      walked += (walked.empty() ? "" : ".") + keys[i];
      YAML::Node next = node[keys[i]];
      if (!next.IsDefined() || next.IsNull()) {
        node[keys[i]] = YAML::Node(YAML::NodeType::Map);
        next.reset(node[keys[i]]);
      } else if (!next.IsMap()) {
        diagnostics.Add(where, walked,
                        "cannot set a key under '" + walked + "', which is '" + NodeText(next) + "', not a map");
        ok = false;
      }
      node.reset(next);
    }
    if (!ok) continue;
    // A plugin block switched to another type: the file's keys of the old plugin go with it.
    const bool plugin_type = keys.back() == kTypeKey && ((keys.size() == 2 && IsRoleBlock(keys[0])) ||
                                                         (keys.size() == 3 && keys[0] == "utilities"));
    if (plugin_type) {
      const std::string note = DropOldPluginKeys(node, walked, value, source_.overrides);
      if (!note.empty()) notes_.push_back(where + ": " + note);
    }
    node[keys.back()] = value;
    source_.overrides.push_back(ConfigSource::Override{key_path, where});
  }
}

fs::path ConfigDocument::Resolve(const std::string& path) const {
  const fs::path p(path);
  return p.is_absolute() ? p : (base_dir_ / p).lexically_normal();
}

// ---- Host blocks -----------------------------------------------------------------------------

}  // namespace mavex
