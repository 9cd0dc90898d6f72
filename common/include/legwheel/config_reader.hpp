// One config loader for every file of the project: YAML, dotted keys, every value checked
// against its allowed range at load, errors that name the file, the key, the value and the range.
//
// The document is parsed once into a small read-only tree (yaml-cpp events, no yaml-cpp node
// graph): look-ups walk it without copying, so loading is linear in the file size. Refused at
// parse, naming the file and line: duplicate keys, keys containing '.', complex (non-scalar)
// keys, recursive aliases, and documents whose alias expansion exceeds kMaxConfigNodes.
#pragma once

#include <cstddef>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace legwheel {

/// Thrown at start-up when a config file is missing, malformed, or has a bad value.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Largest number of nodes a config document may have, counting every alias expanded (each
/// alias counts the whole subtree it refers to). Bounds the work of reading alias bombs.
inline constexpr std::size_t kMaxConfigNodes = std::size_t{1} << 24;

/// Read-only view of one YAML document with range-checked getters.
/// Keys are dotted paths ("mass.crank"). Every getter throws ConfigError on a missing key
/// (unless it takes a default), a value of the wrong type, or a value out of range.
class ConfigReader {
 public:
  /// Parses `path`; throws ConfigError naming the file if it is missing, a directory,
  /// unreadable, or not a valid config document (see the file comment).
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

  struct Node;      // one parsed YAML node (defined in config_reader.cpp)
  struct Document;  // owns the nodes

 private:
  ConfigReader(std::shared_ptr<const Document> doc, const Node* root, std::string source,
               std::string prefix);
  const Node* Find(const std::string& key) const;  // nullptr if absent
  [[noreturn]] void Fail(const std::string& key, const std::string& what) const;

  std::shared_ptr<const Document> doc_;
  const Node* root_ = nullptr;
  std::string source_;
  std::string prefix_;  // dotted path of root_ inside the file, for messages
};

}  // namespace legwheel
