#pragma once
// Declaring plugin parameters. A config struct lists its fields once, in a Visit() template:
//
//   struct RrtStarConfig {
//     int max_iterations = 5000;
//     double goal_bias = 0.05;
//     template <class V> void Visit(V& v) {
//       v("max_iterations", max_iterations, "tree expansions per plan").AtLeast(1);
//       v("goal_bias", goal_bias, "probability of sampling the goal").Within(0.0, 1.0);
//     }
//     void Validate(Rules& rules) const;   // optional: rules that span fields
//   };
//
// The same Visit() reads YAML strictly (config.h), describes the parameters (mavex plugins) and
// writes the effective config. Supported field types: bool, int, std::int64_t, double,
// std::string, std::vector of int/double/std::string, Eigen::Vector3d ([x, y, z]),
// std::optional of any of those, UtilityRef, and nested structs that have their own Visit().
#include <Eigen/Core>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

#include "mavex/core/export.h"

namespace mavex {

/// A parameter that names an entry of the config's `utilities:` map; checked by the host.
struct UtilityRef {
  std::string name;
  bool operator==(const UtilityRef& other) const { return name == other.name; }
};

/// Receives the constraints a Visit() declares on the current field. Each visitor has its own.
class MAVEX_API FieldSink {
 public:
  virtual ~FieldSink();
  /// `allowed` reads after "expected a number ": "in [0, 1]", ">= 1", "one of: a, b".
  virtual void Constraint(const std::string& allowed, bool satisfied) = 0;
  virtual void Require() = 0;
};

MAVEX_API std::string FormatNumber(double value);  // shortest text that reads back exactly
MAVEX_API std::string FormatLimit(double value);   // as FormatNumber, but "1" for 1.0 (messages)

namespace detail {
template <class T, class = void>
struct HasVisit : std::false_type {};
struct NullVisitor;
template <class T>
struct IsOptional : std::false_type {};
template <class T>
struct IsOptional<std::optional<T>> : std::true_type {};
template <class T>
struct IsVector : std::false_type {};
template <class T>
struct IsVector<std::vector<T>> : std::true_type {};

// Applies a predicate to every number a field holds (scalars, lists, vectors, optionals).
template <class T, class P>
bool AllNumbers(const T& value, P pred) {
  if constexpr (IsOptional<T>::value) {
    return !value || AllNumbers(*value, pred);
  } else if constexpr (IsVector<T>::value) {
    for (const auto& x : value) {
      if (!AllNumbers(x, pred)) return false;
    }
    return true;
  } else if constexpr (std::is_same_v<T, Eigen::Vector3d>) {
    return pred(value.x()) && pred(value.y()) && pred(value.z());
  } else {
    static_assert(std::is_arithmetic_v<T> && !std::is_same_v<T, bool>, "numeric constraints need a numeric field");
    return pred(static_cast<double>(value));
  }
}
template <class T, class P>
bool AllStrings(const T& value, P pred) {
  if constexpr (IsOptional<T>::value) {
    return !value || AllStrings(*value, pred);
  } else if constexpr (IsVector<T>::value) {
    for (const auto& x : value) {
      if (!pred(x)) return false;
    }
    return true;
  } else {
    static_assert(std::is_same_v<T, std::string>, "OneOf needs a string field");
    return pred(value);
  }
}
}  // namespace detail

/// The handle a Visit() call returns; its methods declare constraints on the field.
template <class T>
class Field {
 public:
  Field(FieldSink* sink, const T& value) : sink_(sink), value_(value) {}

  Field& Required() {
    if (sink_) sink_->Require();
    return *this;
  }
  Field& AtLeast(double lo) {
    return Numbers(">= " + FormatLimit(lo), [lo](double x) { return x >= lo; });
  }
  Field& AtMost(double hi) {
    return Numbers("<= " + FormatLimit(hi), [hi](double x) { return x <= hi; });
  }
  Field& Within(double lo, double hi) {
    return Numbers("in [" + FormatLimit(lo) + ", " + FormatLimit(hi) + "]",
                   [lo, hi](double x) { return x >= lo && x <= hi; });
  }
  Field& Positive() {
    return Numbers("> 0", [](double x) { return x > 0.0; });
  }
  Field& NonNegative() {
    return Numbers(">= 0", [](double x) { return x >= 0.0; });
  }
  Field& OneOf(const std::vector<std::string>& choices) {
    if (!sink_) return *this;
    std::string allowed = "one of:";
    for (std::size_t i = 0; i < choices.size(); ++i) allowed += (i ? ", " : " ") + choices[i];
    const bool ok = detail::AllStrings(value_, [&](const std::string& s) {
      for (const auto& c : choices) {
        if (c == s) return true;
      }
      return false;
    });
    sink_->Constraint(allowed, ok);
    return *this;
  }
  /// For list fields: exactly n elements.
  Field& Size(std::size_t n) {
    if (!sink_) return *this;
    bool ok = true;
    if constexpr (detail::IsOptional<T>::value) {
      ok = !value_ || value_->size() == n;
    } else {
      ok = value_.size() == n;
    }
    sink_->Constraint("with " + std::to_string(n) + " elements", ok);
    return *this;
  }

 private:
  template <class P>
  Field& Numbers(const std::string& allowed, P pred) {
    if (sink_) sink_->Constraint(allowed, detail::AllNumbers(value_, pred));
    return *this;
  }

  FieldSink* sink_;
  const T& value_;
};

/// Lets Validate() report a rule that spans fields, at the position of one of them.
class MAVEX_API Rules {
 public:
  virtual ~Rules();
  /// Reports `message` against `key` (a field of the struct being validated) unless `ok`.
  virtual void Check(bool ok, const char* key, const std::string& message) = 0;
};

namespace detail {
template <class T>
struct HasVisit<T, std::void_t<decltype(std::declval<T&>().Visit(std::declval<NullVisitor&>()))>> : std::true_type {};
template <class T>
struct IsOptionalStruct : std::false_type {};
template <class T>
struct IsOptionalStruct<std::optional<T>> : HasVisit<T> {};
template <class T, class = void>
struct HasValidate : std::false_type {};
template <class T>
struct HasValidate<T, std::void_t<decltype(std::declval<const T&>().Validate(std::declval<Rules&>()))>>
    : std::true_type {};

// Only used to detect Visit(); never called.
struct NullVisitor {
  template <class T>
  Field<T> operator()(const char*, T& value, const char*) {
    return Field<T>(nullptr, value);
  }
};
}  // namespace detail

}  // namespace mavex
