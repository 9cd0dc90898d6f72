// One source for every config value. Each config struct has a Visit function that names each
// field once, with its file key, allowed range, unit and meaning; the default is the struct's
// member initialiser. The same Visit function drives
//   - loading (LoadVisitor: read, range-check, convert degrees, reject unknown keys),
//   - validation of programmatically built structs (RangeCheckVisitor),
//   - the generated reference docs/config.md and the shipped-file tests (DescribeVisitor).
// Rules between fields (p_exit < p_enter, ...) are explicit checks beside the Visit function.
#pragma once

#include <cstddef>
#include <initializer_list>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "legwheel/config_reader.hpp"

namespace legwheel {

/// One config key: dotted path in the file, unit as written in the file ("" when none), what it
/// means (one line, for the docs), and whether the file must set it.
struct ConfigKey {
  const char* path;
  const char* unit;
  const char* doc;
  bool required = false;
};
inline constexpr bool kRequired = true;

/// Visits the fields of one config struct. The reference is read and/or written.
class ConfigVisitor {
 public:
  virtual ~ConfigVisitor() = default;
  /// A number in [min, max] (the field's unit).
  virtual void Number(const ConfigKey& key, double& value, double min, double max) = 0;
  /// An angle: the field in radians, the file in degrees (key *_deg), range in degrees.
  virtual void Angle(const ConfigKey& key, double& value_rad, double min_deg, double max_deg) = 0;
  virtual void Integer(const ConfigKey& key, long& value, long min, long max) = 0;
  virtual void Bool(const ConfigKey& key, bool& value) = 0;
  /// Free text (names).
  virtual void Text(const ConfigKey& key, std::string& value) = 0;
  /// One of `allowed` (an enum's names, see Enum).
  virtual void Choice(const ConfigKey& key, std::string& value,
                      const std::vector<std::string>& allowed) = 0;
  /// A list of exactly `size` numbers, each in [min, max].
  virtual void Numbers(const ConfigKey& key, double* values, std::size_t size, double min,
                       double max) = 0;

  /// Integer fields of any integral type.
  template <class T>
  void Int(const ConfigKey& key, T& value, long min, long max) {
    long v = static_cast<long>(value);
    Integer(key, v, min, max);
    value = static_cast<T>(v);
  }
  /// Enum fields, with the name of each value as written in the file.
  template <class E>
  void Enum(const ConfigKey& key, E& value,
            std::initializer_list<std::pair<const char*, E>> names) {
    std::vector<std::string> allowed;
    std::string current;
    for (const auto& [name, e] : names) {
      allowed.emplace_back(name);
      if (e == value) current = name;
    }
    Choice(key, current, allowed);
    for (const auto& [name, e] : names) {
      if (current == name) value = e;
    }
  }
};

/// Reads every visited key from a ConfigReader: required keys must be present, optional ones
/// keep the field's value when absent; a value out of range throws at once. Finish() then
/// rejects the keys no field visited and reports a missing required key.
class LoadVisitor final : public ConfigVisitor {
 public:
  explicit LoadVisitor(const ConfigReader& reader) : r_(reader) {}
  void Number(const ConfigKey& key, double& value, double min, double max) override;
  void Angle(const ConfigKey& key, double& value_rad, double min_deg, double max_deg) override;
  void Integer(const ConfigKey& key, long& value, long min, long max) override;
  void Bool(const ConfigKey& key, bool& value) override;
  void Text(const ConfigKey& key, std::string& value) override;
  void Choice(const ConfigKey& key, std::string& value,
              const std::vector<std::string>& allowed) override;
  void Numbers(const ConfigKey& key, double* values, std::size_t size, double min,
               double max) override;
  /// True if the file sets `path` (for defaults that depend on other fields).
  bool Has(const std::string& path) const { return r_.Has(path); }
  /// Throws ConfigError naming every key of the file that no field visited and every required
  /// key that was missing (both in one message: a missing key is often a misspelt one).
  void Finish() const;

 private:
  bool Wanted(const ConfigKey& key);  // records the key; true if it is to be read
  const ConfigReader& r_;
  std::vector<std::string> known_;
  std::string missing_;  // first missing required key's error, reported by Finish()
};

/// Checks every visited field against its range (programmatically built configs); throws
/// ConfigError "<what>: key '<path>': value v is outside the allowed range [min, max] unit".
class RangeCheckVisitor final : public ConfigVisitor {
 public:
  explicit RangeCheckVisitor(std::string what) : what_(std::move(what)) {}
  void Number(const ConfigKey& key, double& value, double min, double max) override;
  void Angle(const ConfigKey& key, double& value_rad, double min_deg, double max_deg) override;
  void Integer(const ConfigKey& key, long& value, long min, long max) override;
  void Bool(const ConfigKey&, bool&) override {}
  void Text(const ConfigKey&, std::string&) override {}
  void Choice(const ConfigKey& key, std::string& value,
              const std::vector<std::string>& allowed) override;
  void Numbers(const ConfigKey& key, double* values, std::size_t size, double min,
               double max) override;

 private:
  std::string what_;
};

/// One visited field, as the docs and the tests see it: the exact field values (angles in
/// radians, as stored) and the value and range as the file writes them (angles in degrees).
struct ConfigFieldInfo {
  std::string path, unit, doc;
  bool required = false;
  std::vector<double> numbers;  ///< number, angle (rad), integer, bool (0/1) or list values
  std::string text;             ///< choice value
  std::string value_text;       ///< the value as it would be written in the file
  std::string range_text;       ///< "[min, max]", "true / false" or "a, b, c"
  /// Numeric range as the file writes it (angles in degrees); NaN for text, choice and bool.
  double min = std::numeric_limits<double>::quiet_NaN();
  double max = std::numeric_limits<double>::quiet_NaN();
};

/// The field whose path is `path` among `fields`; throws std::logic_error when there is none
/// (a program asking for a key its own visit function does not have).
const ConfigFieldInfo& FindField(const std::vector<ConfigFieldInfo>& fields,
                                 const std::string& path);

/// Records every visited field (Describe(), docs/config.md, the shipped-file tests).
class DescribeVisitor final : public ConfigVisitor {
 public:
  void Number(const ConfigKey& key, double& value, double min, double max) override;
  void Angle(const ConfigKey& key, double& value_rad, double min_deg, double max_deg) override;
  void Integer(const ConfigKey& key, long& value, long min, long max) override;
  void Bool(const ConfigKey& key, bool& value) override;
  void Text(const ConfigKey& key, std::string& value) override;
  void Choice(const ConfigKey& key, std::string& value,
              const std::vector<std::string>& allowed) override;
  void Numbers(const ConfigKey& key, double* values, std::size_t size, double min,
               double max) override;
  const std::vector<ConfigFieldInfo>& fields() const { return fields_; }

 private:
  ConfigFieldInfo& Add(const ConfigKey& key);
  std::vector<ConfigFieldInfo> fields_;
};

/// Loads `T` from a reader with its Visit function: defaults from T{}, every key read and
/// range-checked, unknown keys rejected.
template <class T, class VisitFn>
T LoadWithVisitor(const ConfigReader& reader, VisitFn visit) {
  T value{};
  LoadVisitor loader(reader);
  visit(loader, value);
  loader.Finish();
  return value;
}

/// The fields of `value` as visited by `visit`.
template <class T, class VisitFn>
std::vector<ConfigFieldInfo> DescribeFields(const T& value, VisitFn visit) {
  T copy = value;
  DescribeVisitor describe;
  visit(describe, copy);
  return describe.fields();
}

/// Range-checks `value` with `visit`; `what` names it in errors (e.g. "estimator config").
template <class T, class VisitFn>
void CheckRanges(const T& value, VisitFn visit, const std::string& what) {
  T copy = value;
  RangeCheckVisitor check(what);
  visit(check, copy);
}

/// "key: a_value != b_value" for every field whose exact values differ between `a` and `b`
/// (same visit function), and for fields present in only one of them.
std::vector<std::string> ConfigFieldDifferences(const std::vector<ConfigFieldInfo>& a,
                                                const std::vector<ConfigFieldInfo>& b);

/// Markdown table (key, default, range, unit, meaning) of the fields of one file. Required keys
/// show "required" and, with `show_required_values`, the value of the described struct.
std::string ConfigFieldTable(const std::vector<ConfigFieldInfo>& fields,
                             bool show_required_values = true);

}  // namespace legwheel
