// Settings declared once. Every settings struct (FieldConfig, GateConfig, ...) lists its fields in
// a static `Fields(self, visitor)` function: name, member, unit, meaning and allowed range. That
// one list drives validation (CheckFields below), YAML parsing, the canonical dump the config hash
// covers, and the key reference `mmrl keys` prints (bench/config). In the spirit of EnvPool's
// env_spec and Box2D's def structs: defaults stay plain member initialisers.
//
//   struct FieldConfig {
//     double width = 3.0;
//     template <class S, class V> static void Fields(S& s, V& v) {
//       v("width", s.width, Spec("m", "size along x").Above(0));
//     }
//   };
//
// A visitor is called as v(name, member, spec) for members of type double, int, std::uint64_t,
// bool, std::string, std::vector<double> and std::vector<std::string>, and as v.Section(name, sub)
// for a nested settings struct (dotted keys: "opponent.speed").
#pragma once

#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace mmrl {

/// A setting out of range. Names the parameters by their dotted paths inside the settings struct
/// that was validated ("opponent.speed") and says what was expected; the config layer turns the
/// paths into file:line:col of the YAML keys. Lower layers never format file positions.
class ParameterError : public std::invalid_argument {
 public:
  ParameterError(std::string parameter, std::string problem);
  ParameterError(std::vector<std::string> parameters, std::string problem);
  /// The parameters involved, most specific first (never empty).
  const std::vector<std::string>& Parameters() const { return parameters_; }
  /// What was wrong: "expected a number > 0, got -1".
  const std::string& Problem() const { return problem_; }
  /// The same error with "prefix." before every parameter (a struct validated inside another).
  ParameterError Within(const std::string& prefix) const;

 private:
  std::vector<std::string> parameters_;
  std::string problem_;
};

/// Runs `validate` and re-throws its ParameterError with `prefix.` before each parameter.
template <class F>
void ValidateWithin(const std::string& prefix, F&& validate) {
  try {
    validate();
  } catch (const ParameterError& e) {
    throw e.Within(prefix);
  }
}

/// What one field may hold, its unit and its meaning. Built fluently: Spec("m", "...").Above(0).
struct Spec {
  const char* unit = "";                                 ///< SI unit, "" when dimensionless
  const char* doc = "";                                  ///< one line: what the field is for
  double lo = -std::numeric_limits<double>::infinity();  ///< numbers (and list elements): lower bound
  double hi = std::numeric_limits<double>::infinity();   ///< upper bound
  bool lo_open = false, hi_open = false;                 ///< bounds excluded
  std::size_t min_size = 0;                              ///< lists: fewest elements
  bool increasing = false;                               ///< lists of numbers: strictly increasing
  bool unique = false;                                   ///< lists: no element twice
  bool file_name = false;                         ///< names: letters, digits, '.', '_', '-' only, not starting with '.'
  bool (*allowed)(const std::string&) = nullptr;  ///< names: the registry that knows them
  std::string (*allowed_names)() = nullptr;       ///< "a, b, c" for messages and docs
  const char* noun = "name";                      ///< what the names are ("behaviour", "agent")
  double special = std::numeric_limits<double>::quiet_NaN();  ///< numbers: one value allowed outside the range
  const char* special_means = "";                             ///< what it means ("inherit")

  Spec() = default;
  Spec(const char* unit_, const char* doc_) : unit(unit_), doc(doc_) {}
  Spec Above(double v) const {
    Spec s = *this;
    s.lo = v;
    s.lo_open = true;
    return s;
  }
  Spec AtLeast(double v) const {
    Spec s = *this;
    s.lo = v;
    s.lo_open = false;
    return s;
  }
  Spec Below(double v) const {
    Spec s = *this;
    s.hi = v;
    s.hi_open = true;
    return s;
  }
  Spec AtMost(double v) const {
    Spec s = *this;
    s.hi = v;
    s.hi_open = false;
    return s;
  }
  /// `v` is allowed too, meaning `means` (e.g. -1: inherit), whatever the range says.
  Spec Or(double v, const char* means) const {
    Spec s = *this;
    s.special = v;
    s.special_means = means;
    return s;
  }
  Spec NonEmpty() const {
    Spec s = *this;
    s.min_size = 1;
    return s;
  }
  Spec Increasing() const {
    Spec s = *this;
    s.increasing = true;
    return s;
  }
  Spec Unique() const {
    Spec s = *this;
    s.unique = true;
    return s;
  }
  Spec FileName() const {
    Spec s = *this;
    s.file_name = true;
    return s;
  }
  Spec OneOf(bool (*known)(const std::string&), std::string (*names)(), const char* what = "name") const {
    Spec s = *this;
    s.allowed = known;
    s.allowed_names = names;
    s.noun = what;
    return s;
  }

  /// "a number > 0", "an integer in [1, 10]", "a list of at least 1 distinct names from a, b"...
  std::string Expected(const char* kind) const;
  /// The range alone ("> 0", "in [0, 1)"), empty when unbounded.
  std::string Range(bool integer) const;
};

/// `text` with each NUL shown as \x00: an exception's message is read up to its first NUL.
std::string WithoutNul(std::string text);

/// A plain file name: letters, digits, '.', '_', '-', not starting with '.' (so never a path),
/// at most kMaxFileName characters (a file system's limit is 255 bytes, and mmrl adds suffixes).
inline constexpr std::size_t kMaxFileName = 200;
bool SafeFileName(const std::string& v);

/// Value checks against a Spec; each throws ParameterError(key, "expected ..., got ...").
void CheckValue(const std::string& key, double v, const Spec& spec);
void CheckValue(const std::string& key, int v, const Spec& spec);
void CheckValue(const std::string& key, std::uint64_t v, const Spec& spec);
void CheckValue(const std::string& key, bool v, const Spec& spec);
void CheckValue(const std::string& key, const std::string& v, const Spec& spec);
void CheckValue(const std::string& key, const std::vector<double>& v, const Spec& spec);
void CheckValue(const std::string& key, const std::vector<std::string>& v, const Spec& spec);

/// Shared part of visitors: the dotted prefix of the section being visited.
template <class Derived>
class FieldVisitor {
 public:
  /// Visits the fields of a nested settings struct under `name.`.
  template <class C>
  void Section(const std::string& name, C& sub) {
    const std::string saved = prefix_;
    prefix_ = Key(name);
    std::remove_const_t<C>::Fields(sub, static_cast<Derived&>(*this));
    prefix_ = saved;
  }
  /// The dotted key of field `name` in the current section.
  std::string Key(const std::string& name) const { return prefix_.empty() ? name : prefix_ + "." + name; }

 private:
  std::string prefix_;
};

/// The visitor of CheckFields.
class FieldChecker : public FieldVisitor<FieldChecker> {
 public:
  template <class T>
  void operator()(const std::string& name, const T& value, const Spec& spec) {
    CheckValue(Key(name), value, spec);
  }
};

/// Checks every field of `config` against its Spec (cross-field rules stay in each Validate()).
template <class C>
void CheckFields(const C& config) {
  FieldChecker checker;
  C::Fields(config, checker);
}

/// A setting mmrl once had, as one line of a stored run's canonical dump, and the line it means
/// now: a stored "synthetic.enabled: true" reads as "world: synthetic" when a run is resumed.
struct RetiredSetting {
  const char* line;         ///< "key: value" as a dump of the time wrote it
  const char* replacement;  ///< the "key: value" line of today with the same meaning
};

}  // namespace mmrl
