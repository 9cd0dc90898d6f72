// One config loader for every file of the project: YAML, dotted keys, every value checked
// against its allowed range at load, errors that name the file, the key, the value and the range.
#pragma once

#include <yaml-cpp/yaml.h>

#include <stdexcept>
#include <string>
#include <vector>

namespace legwheel {

/// Thrown at start-up when a config file is missing, malformed, or has a bad value.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Read-only view of one YAML document with range-checked getters.
/// Keys are dotted paths ("mass.crank"). Every getter throws ConfigError on a missing key
/// (unless it takes a default), a value of the wrong type, or a value out of range.
class ConfigReader {
 public:
  /// Wraps an already parsed document; `source` names it in error messages.
  ConfigReader(YAML::Node root, std::string source);
  /// Parses `path`; throws ConfigError naming the file if it cannot be read or parsed.
  static ConfigReader FromFile(const std::string& path);
  /// Parses YAML text (tests, inline overrides); `source` names it in errors.
  static ConfigReader FromString(const std::string& text, const std::string& source);

  bool Has(const std::string& key) const;
  /// Required number in [min, max].
  double Number(const std::string& key, double min, double max) const;
  /// Optional number in [min, max]; `fallback` when the key is absent.
  double Number(const std::string& key, double min, double max, double fallback) const;
  /// Required integer in [min, max].
  long Integer(const std::string& key, long min, long max) const;
  long Integer(const std::string& key, long min, long max, long fallback) const;
  bool Bool(const std::string& key) const;
  bool Bool(const std::string& key, bool fallback) const;
  /// Required string; if `allowed` is not empty the value must be one of them.
  std::string String(const std::string& key, const std::vector<std::string>& allowed = {}) const;
  std::string String(const std::string& key, const std::vector<std::string>& allowed,
                     const std::string& fallback) const;
  /// Required list of exactly `size` numbers (size 0: any length >= 1), each in [min, max].
  std::vector<double> Numbers(const std::string& key, size_t size, double min, double max) const;

  /// Sub-document at `key` (must be a map), for nested loaders.
  ConfigReader Section(const std::string& key) const;
  const std::string& source() const { return source_; }

  /// Throws ConfigError naming every key of the document not in `known` (dotted leaf keys).
  /// Catches typos that would otherwise silently fall back to defaults.
  void RejectUnknownKeys(const std::vector<std::string>& known) const;

 private:
  YAML::Node Find(const std::string& key) const;  // undefined node if absent
  [[noreturn]] void Fail(const std::string& key, const std::string& what) const;

  YAML::Node root_;
  std::string source_;
  std::string prefix_;  // dotted path of root_ inside the file, for messages
};

}  // namespace legwheel
