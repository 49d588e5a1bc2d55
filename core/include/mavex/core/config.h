#pragma once
// Strict reading of config blocks into structs with a Visit() (see params.h), describing their
// parameters, and writing them back with defaults filled in.
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "mavex/core/errors.h"
#include "mavex/core/export.h"
#include "mavex/core/params.h"

namespace mavex {

/// Where a config came from: the file and the --set overrides applied to it. Names positions.
struct MAVEX_API ConfigSource {
  std::filesystem::path file;  // empty for a config built in memory
  struct Override {
    std::string key_path;  // "mission.start"
    std::string text;      // "--set mission.start=[0,0,1,0]"
  };
  std::vector<Override> overrides;

  /// "file:line:column" (1-based) of a node, or the --set text when key_path comes from one.
  std::string Where(const std::string& key_path, const YAML::Mark& mark) const;
};

/// Collects every problem of a config before anything is thrown.
class MAVEX_API Diagnostics {
 public:
  void Add(std::string where, std::string key_path, std::string message);
  bool empty() const { return items_.empty(); }
  std::size_t size() const { return items_.size(); }
  const std::vector<Diagnostic>& items() const { return items_; }
  /// Throws ConfigError with everything collected, if anything was.
  void ThrowIfAny() const;

 private:
  std::vector<Diagnostic> items_;
};

/// A YAML map to read, with its key path and source.
struct ConfigBlock {
  YAML::Node node;                    // a map (or null for an absent block)
  std::string path;                   // "path_planner", "utilities.entropy", "" for the root
  const ConfigSource* source;         // never null
  std::vector<std::string> reserved;  // keys the host owns in this block (e.g. "type")

  std::string KeyPath(const std::string& key) const { return path.empty() ? key : path + "." + key; }
};

/// map[key] without yaml-cpp's traps: it never inserts, and a missing key (or a map that is not
/// one) gives an undefined node that is safe to query; yaml-cpp's own "zombie" node for a missing
/// key throws on Type(), Mark(), reset() and assignment.
MAVEX_API YAML::Node Lookup(const YAML::Node& map, const std::string& key);

/// The closest candidate to `word` by edit distance, if close enough to suggest.
MAVEX_API std::optional<std::string> DidYouMean(const std::string& word, const std::vector<std::string>& candidates);
/// "a, b, c" (or "(none)").
MAVEX_API std::string JoinNames(const std::vector<std::string>& names);
/// A node as one line of YAML text, for messages.
MAVEX_API std::string NodeText(const YAML::Node& node);

// ---- Field types -----------------------------------------------------------------------------

/// How each field type is named, read and written. `name` appears in `mavex plugins`,
/// `described` in messages ("expected a number, got 'x'").
template <class T, class = void>
struct ParamTraits;

template <>
struct ParamTraits<bool> {
  static std::string Name() { return "bool"; }
  static std::string Described() { return "a boolean (true or false)"; }
  static bool Decode(const YAML::Node& n, bool& out) { return n.IsScalar() && YAML::convert<bool>::decode(n, out); }
  static void Encode(YAML::Emitter& e, bool v) { e << (v ? "true" : "false"); }
};
template <class T>
struct ParamTraits<T, std::enable_if_t<std::is_same_v<T, int> || std::is_same_v<T, std::int64_t>>> {
  static std::string Name() { return "int"; }
  static std::string Described() { return "an integer"; }
  static bool Decode(const YAML::Node& n, T& out) {
    if (!n.IsScalar()) return false;
    const std::string& s = n.Scalar();
    if (s.empty() || s.find_first_not_of("+-0123456789") != std::string::npos) return false;
    return YAML::convert<T>::decode(n, out);
  }
  static void Encode(YAML::Emitter& e, T v) { e << std::to_string(v); }
};
template <>
struct ParamTraits<double> {
  static std::string Name() { return "number"; }
  static std::string Described() { return "a number"; }
  static bool Decode(const YAML::Node& n, double& out) {
    return n.IsScalar() && YAML::convert<double>::decode(n, out) && std::isfinite(out);
  }
  static void Encode(YAML::Emitter& e, double v) { e << FormatNumber(v); }
};
template <>
struct ParamTraits<std::string> {
  static std::string Name() { return "string"; }
  static std::string Described() { return "a string"; }
  static bool Decode(const YAML::Node& n, std::string& out) {
    if (!n.IsScalar()) return false;
    out = n.Scalar();
    return true;
  }
  static void Encode(YAML::Emitter& e, const std::string& v) { e << YAML::DoubleQuoted << v; }
};
template <>
struct ParamTraits<UtilityRef> {
  static std::string Name() { return "utility name"; }
  static std::string Described() { return "the name of an entry of `utilities:`"; }
  static bool Decode(const YAML::Node& n, UtilityRef& out) { return ParamTraits<std::string>::Decode(n, out.name); }
  static void Encode(YAML::Emitter& e, const UtilityRef& v) { ParamTraits<std::string>::Encode(e, v.name); }
};
template <>
struct ParamTraits<Eigen::Vector3d> {
  static std::string Name() { return "[x, y, z]"; }
  static std::string Described() { return "a list of 3 numbers [x, y, z]"; }
  static bool Decode(const YAML::Node& n, Eigen::Vector3d& out) {
    if (!n.IsSequence() || n.size() != 3) return false;
    for (int i = 0; i < 3; ++i) {
      if (!ParamTraits<double>::Decode(n[i], out[i])) return false;
    }
    return true;
  }
  static void Encode(YAML::Emitter& e, const Eigen::Vector3d& v) {
    e << YAML::Flow << YAML::BeginSeq;
    for (int i = 0; i < 3; ++i) e << FormatNumber(v[i]);
    e << YAML::EndSeq;
  }
};
template <class T>
struct ParamTraits<std::vector<T>> {
  static std::string Name() { return "list of " + ParamTraits<T>::Name(); }
  static std::string Described() { return "a list of " + ParamTraits<T>::Name() + "s"; }
  static bool Decode(const YAML::Node& n, std::vector<T>& out) {
    if (!n.IsSequence()) return false;
    std::vector<T> values(n.size());
    for (std::size_t i = 0; i < n.size(); ++i) {
      if (!ParamTraits<T>::Decode(n[i], values[i])) return false;
    }
    out = std::move(values);
    return true;
  }
  static void Encode(YAML::Emitter& e, const std::vector<T>& v) {
    e << YAML::Flow << YAML::BeginSeq;
    for (const auto& x : v) ParamTraits<T>::Encode(e, x);
    e << YAML::EndSeq;
  }
};
template <class T>
struct ParamTraits<std::optional<T>> {
  static std::string Name() { return ParamTraits<T>::Name(); }
  static std::string Described() { return ParamTraits<T>::Described() + " (or null)"; }
  static bool Decode(const YAML::Node& n, std::optional<T>& out) {
    if (n.IsNull()) {
      out.reset();
      return true;
    }
    T value{};
    if (!ParamTraits<T>::Decode(n, value)) return false;
    out = std::move(value);
    return true;
  }
  static void Encode(YAML::Emitter& e, const std::optional<T>& v) {
    if (v) {
      ParamTraits<T>::Encode(e, *v);
    } else {
      e << YAML::Null;
    }
  }
};

/// Text of a value as it would appear in YAML.
template <class T>
std::string EncodeText(const T& value) {
  YAML::Emitter e;
  ParamTraits<T>::Encode(e, value);
  return e.c_str();
}

// ---- Reading -------------------------------------------------------------------------------

/// Reads a block into a struct: every key must be a declared field (or reserved), of the right
/// type and within its constraints; required fields must be present. Reports into Diagnostics
/// and goes on, so that one pass finds every problem of the block.
class MAVEX_API ReadVisitor {
 public:
  ReadVisitor(const ConfigBlock& block, Diagnostics& diagnostics);
  ReadVisitor(const ReadVisitor&) = delete;
  ReadVisitor& operator=(const ReadVisitor&) = delete;

  template <class T>
  Field<T> operator()(const char* key, T& value, const char* /*doc*/) {
    BeginField(key);
    const YAML::Node child = Child(key);
    if constexpr (detail::HasVisit<T>::value) {
      sink_.Arm(key, child, "a map");
      if (child) ReadNested(key, child, value);
      return Field<T>(&sink_, value);
    } else if constexpr (detail::IsOptionalStruct<T>::value) {
      sink_.Arm(key, child, "a map");
      if (child && !child.IsNull()) ReadNested(key, child, value.emplace());
      return Field<T>(&sink_, value);
    } else {
      if (child && !ParamTraits<T>::Decode(child, value)) {
        TypeError(key, child, ParamTraits<T>::Described());
      } else {
        sink_.Arm(key, child, ParamTraits<T>::Described());
      }
      if constexpr (std::is_same_v<T, UtilityRef> || std::is_same_v<T, std::optional<UtilityRef>>) {
        if (child) NoteUtilityRef(key, child);
      }
      return Field<T>(&sink_, value);
    }
  }

  /// Reports unknown keys (with a did-you-mean) and non-map blocks. Call after Visit().
  void Finish();
  /// Names of utilities referred to by UtilityRef fields, with their positions (for the host).
  struct Reference {
    std::string name, key_path, where;
  };
  const std::vector<Reference>& utility_refs() const { return refs_; }
  Rules& rules() { return rules_; }
  bool failed() const { return diagnostics_.size() > errors_at_start_; }

 private:
  class Sink final : public FieldSink {
   public:
    explicit Sink(ReadVisitor& owner) : owner_(owner) {}
    void Arm(const char* key, const YAML::Node& child, std::string described);
    void Disarm() { armed_ = false; }
    void Constraint(const std::string& allowed, bool satisfied) override;
    void Require() override;

   private:
    ReadVisitor& owner_;
    bool armed_ = false;
    const char* key_ = "";
    YAML::Node child_;
    std::string described_;
  };
  class BlockRules final : public Rules {
   public:
    explicit BlockRules(ReadVisitor& owner) : owner_(owner) {}
    void Check(bool ok, const char* key, const std::string& message) override;

   private:
    ReadVisitor& owner_;
  };

  void BeginField(const char* key);
  YAML::Node Child(const char* key) const;
  void TypeError(const char* key, const YAML::Node& child, const std::string& described);
  void NoteUtilityRef(const char* key, const YAML::Node& child);
  template <class T>
  void ReadNested(const char* key, const YAML::Node& child, T& value);
  std::string WhereKey(const char* key) const;

  ConfigBlock block_;
  Diagnostics& diagnostics_;
  std::size_t errors_at_start_;
  std::vector<std::string> known_;
  std::vector<Reference> refs_;
  Sink sink_;
  BlockRules rules_;
  friend class Sink;
  friend class BlockRules;
};

/// Reads `block` into a C (defaults from C's initialisers), running C::Validate() when the
/// fields themselves are fine. Problems go to `diagnostics`; `refs`, if given, collects the
/// utility names the block refers to.
template <class C>
C ReadConfig(const ConfigBlock& block, Diagnostics& diagnostics, std::vector<ReadVisitor::Reference>* refs = nullptr) {
  C config{};
  ReadVisitor visitor(block, diagnostics);
  config.Visit(visitor);
  visitor.Finish();
  if constexpr (detail::HasValidate<C>::value) {
    if (!visitor.failed()) config.Validate(visitor.rules());
  }
  if (refs) refs->insert(refs->end(), visitor.utility_refs().begin(), visitor.utility_refs().end());
  return config;
}

/// Reads a block and throws ConfigError with everything wrong in it.
template <class C>
C ReadConfigOrThrow(const ConfigBlock& block) {
  Diagnostics diagnostics;
  C config = ReadConfig<C>(block, diagnostics);
  diagnostics.ThrowIfAny();
  return config;
}

template <class T>
void ReadVisitor::ReadNested(const char* key, const YAML::Node& child, T& value) {
  if (!child.IsMap()) {
    TypeError(key, child, "a map");
    return;
  }
  ConfigBlock nested{child, block_.KeyPath(key), block_.source, {}};
  ReadVisitor inner(nested, diagnostics_);
  value.Visit(inner);
  inner.Finish();
  if constexpr (detail::HasValidate<T>::value) {
    if (!inner.failed()) value.Validate(inner.rules());
  }
  refs_.insert(refs_.end(), inner.utility_refs().begin(), inner.utility_refs().end());
}

// ---- Describing ----------------------------------------------------------------------------

/// One declared parameter, as `mavex plugins` shows it.
struct ParamInfo {
  std::string name;           // key, dotted for nested structs ("bounds_m.min")
  std::string type;           // "number", "int", "bool", "string", "[x, y, z]", "list of number", ...
  std::string default_value;  // YAML text of the default ("null" when there is none)
  std::string range;          // constraints, "; "-separated ("in [0, 1]"), may be empty
  std::string doc;            // one line
  bool required = false;
};

class MAVEX_API SchemaVisitor {
 public:
  explicit SchemaVisitor(std::vector<ParamInfo>& out, std::string prefix = "")
      : out_(out), prefix_(std::move(prefix)), sink_(*this) {}
  SchemaVisitor(const SchemaVisitor&) = delete;
  SchemaVisitor& operator=(const SchemaVisitor&) = delete;

  template <class T>
  Field<T> operator()(const char* key, T& value, const char* doc) {
    if constexpr (detail::HasVisit<T>::value) {
      SchemaVisitor inner(out_, prefix_ + key + ".");
      value.Visit(inner);
      return Field<T>(&sink_, value);
    } else if constexpr (detail::IsOptionalStruct<T>::value) {
      out_.push_back(ParamInfo{prefix_ + key, "map", "null", "", doc, false});
      typename T::value_type inner_defaults{};
      SchemaVisitor inner(out_, prefix_ + key + ".");
      inner_defaults.Visit(inner);
      return Field<T>(&sink_, value);
    } else {
      out_.push_back(ParamInfo{prefix_ + key, ParamTraits<T>::Name(), EncodeText(value), "", doc, false});
      return Field<T>(&sink_, value);
    }
  }

 private:
  class Sink final : public FieldSink {
   public:
    explicit Sink(SchemaVisitor& owner) : owner_(owner) {}
    void Constraint(const std::string& allowed, bool) override;
    void Require() override;

   private:
    SchemaVisitor& owner_;
  };
  std::vector<ParamInfo>& out_;
  std::string prefix_;
  Sink sink_;
};

/// The parameters a config struct declares, with the struct's defaults.
template <class C>
std::vector<ParamInfo> DescribeConfig() {
  std::vector<ParamInfo> params;
  C defaults{};
  SchemaVisitor visitor(params);
  defaults.Visit(visitor);
  return params;
}

// ---- Writing -------------------------------------------------------------------------------

/// Writes the fields of a struct into an open YAML map, marking with a comment the ones that
/// were not in `given` (the block as the user wrote it) and so hold their default.
class MAVEX_API EmitVisitor {
 public:
  EmitVisitor(YAML::Emitter& out, YAML::Node given) : out_(out), given_(std::move(given)) {}
  EmitVisitor(const EmitVisitor&) = delete;
  EmitVisitor& operator=(const EmitVisitor&) = delete;

  template <class T>
  Field<T> operator()(const char* key, T& value, const char*) {
    const YAML::Node child = Lookup(given_, key);
    const bool given = child.IsDefined();
    out_ << YAML::Key << key << YAML::Value;
    if constexpr (detail::HasVisit<T>::value) {
      out_ << YAML::BeginMap;
      EmitVisitor inner(out_, child);
      value.Visit(inner);
      out_ << YAML::EndMap;
    } else if constexpr (detail::IsOptionalStruct<T>::value) {
      if (value) {
        out_ << YAML::BeginMap;
        EmitVisitor inner(out_, child);
        value->Visit(inner);
        out_ << YAML::EndMap;
      } else {
        out_ << YAML::Null;
        if (!given) out_ << YAML::Comment("default");
      }
    } else {
      ParamTraits<T>::Encode(out_, value);
      if (!given) out_ << YAML::Comment("default");
    }
    return Field<T>(nullptr, value);
  }

 private:
  YAML::Emitter& out_;
  YAML::Node given_;
};

/// Writes `config`'s fields into the open map of `out`.
template <class C>
void EmitConfig(YAML::Emitter& out, const C& config, const YAML::Node& given) {
  C copy = config;  // Visit() takes its fields by non-const reference
  EmitVisitor visitor(out, given);
  copy.Visit(visitor);
}

}  // namespace mavex
