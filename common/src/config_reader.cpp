#include "legwheel/config_reader.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <sstream>

namespace legwheel {
namespace {

std::vector<std::string> SplitKey(const std::string& key) {
  std::vector<std::string> parts;
  std::stringstream ss(key);
  std::string part;
  while (std::getline(ss, part, '.')) parts.push_back(part);
  return parts;
}

std::string Range(double min, double max) {
  std::ostringstream os;
  os << "[" << min << ", " << max << "]";
  return os.str();
}

}  // namespace

ConfigReader::ConfigReader(YAML::Node root, std::string source)
    : root_(std::move(root)), source_(std::move(source)) {
  if (!root_.IsMap()) throw ConfigError(source_ + ": expected a map of keys at the top level");
}

ConfigReader ConfigReader::FromFile(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw ConfigError(path + ": cannot open config file");
  } catch (const YAML::Exception& e) {
    throw ConfigError(path + ": YAML parse error: " + e.what());
  }
  return ConfigReader(root, path);
}

ConfigReader ConfigReader::FromString(const std::string& text, const std::string& source) {
  try {
    return ConfigReader(YAML::Load(text), source);
  } catch (const YAML::Exception& e) {
    throw ConfigError(source + ": YAML parse error: " + e.what());
  }
}

YAML::Node ConfigReader::Find(const std::string& key) const {
  // yaml-cpp's operator[] on a const node does not insert; walk with fresh handles.
  YAML::Node node = YAML::Clone(root_);
  for (const std::string& part : SplitKey(key)) {
    if (!node.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
    YAML::Node next = node[part];
    if (!next.IsDefined()) return YAML::Node(YAML::NodeType::Undefined);
    node = next;
  }
  return node;
}

void ConfigReader::Fail(const std::string& key, const std::string& what) const {
  throw ConfigError(source_ + ": key '" + prefix_ + key + "': " + what);
}

bool ConfigReader::Has(const std::string& key) const { return Find(key).IsDefined(); }

double ConfigReader::Number(const std::string& key, double min, double max) const {
  YAML::Node n = Find(key);
  if (!n.IsDefined()) Fail(key, "missing (number in " + Range(min, max) + ")");
  double v = 0.0;
  try {
    if (!n.IsScalar()) throw YAML::Exception(YAML::Mark(), "not a scalar");
    v = n.as<double>();
  } catch (const YAML::Exception&) {
    Fail(key, "expected a number in " + Range(min, max));
  }
  if (!std::isfinite(v) || v < min || v > max) {
    std::ostringstream os;
    os << "value " << n.Scalar() << " is outside the allowed range " << Range(min, max);
    Fail(key, os.str());
  }
  return v;
}

double ConfigReader::Number(const std::string& key, double min, double max, double fallback) const {
  return Has(key) ? Number(key, min, max) : fallback;
}

long ConfigReader::Integer(const std::string& key, long min, long max) const {
  YAML::Node n = Find(key);
  const std::string range = Range(static_cast<double>(min), static_cast<double>(max));
  if (!n.IsDefined()) Fail(key, "missing (integer in " + range + ")");
  long v = 0;
  try {
    if (!n.IsScalar()) throw YAML::Exception(YAML::Mark(), "not a scalar");
    v = n.as<long>();
  } catch (const YAML::Exception&) {
    Fail(key, "expected an integer in " + range);
  }
  if (v < min || v > max)
    Fail(key, "value " + n.Scalar() + " is outside the allowed range " + range);
  return v;
}

long ConfigReader::Integer(const std::string& key, long min, long max, long fallback) const {
  return Has(key) ? Integer(key, min, max) : fallback;
}

bool ConfigReader::Bool(const std::string& key) const {
  YAML::Node n = Find(key);
  if (!n.IsDefined()) Fail(key, "missing (true or false)");
  try {
    return n.as<bool>();
  } catch (const YAML::Exception&) {
    Fail(key, "value '" + (n.IsScalar() ? n.Scalar() : std::string("?")) +
                  "' is not a boolean (true or false)");
  }
}

bool ConfigReader::Bool(const std::string& key, bool fallback) const {
  return Has(key) ? Bool(key) : fallback;
}

std::string ConfigReader::String(const std::string& key,
                                 const std::vector<std::string>& allowed) const {
  YAML::Node n = Find(key);
  std::string choices;
  for (const auto& a : allowed) choices += (choices.empty() ? "" : ", ") + a;
  if (!n.IsDefined())
    Fail(key, allowed.empty() ? "missing (string)" : "missing (one of " + choices + ")");
  if (!n.IsScalar()) Fail(key, "expected a string");
  std::string v = n.Scalar();
  if (!allowed.empty() && std::find(allowed.begin(), allowed.end(), v) == allowed.end()) {
    Fail(key, "value '" + v + "' is not one of " + choices);
  }
  return v;
}

std::string ConfigReader::String(const std::string& key, const std::vector<std::string>& allowed,
                                 const std::string& fallback) const {
  return Has(key) ? String(key, allowed) : fallback;
}

std::vector<double> ConfigReader::Numbers(const std::string& key, size_t size, double min,
                                          double max) const {
  YAML::Node n = Find(key);
  const std::string what = (size ? "a list of " + std::to_string(size) : std::string("a list of")) +
                           " numbers in " + Range(min, max);
  if (!n.IsDefined()) Fail(key, "missing (" + what + ")");
  if (!n.IsSequence() || (size && n.size() != size) || n.size() == 0) Fail(key, "expected " + what);
  std::vector<double> out;
  for (size_t i = 0; i < n.size(); ++i) {
    double v = 0.0;
    try {
      v = n[i].as<double>();
    } catch (const YAML::Exception&) {
      Fail(key, "element " + std::to_string(i) + " is not a number; expected " + what);
    }
    if (!std::isfinite(v) || v < min || v > max) {
      Fail(key, "element " + std::to_string(i) + " = " + n[i].Scalar() +
                    " is outside the allowed range " + Range(min, max));
    }
    out.push_back(v);
  }
  return out;
}

ConfigReader ConfigReader::Section(const std::string& key) const {
  YAML::Node n = Find(key);
  if (!n.IsDefined()) Fail(key, "missing section");
  if (!n.IsMap()) Fail(key, "expected a map of keys");
  ConfigReader sub(n, source_);
  sub.prefix_ = prefix_ + key + ".";
  return sub;
}

void ConfigReader::RejectUnknownKeys(const std::vector<std::string>& known) const {
  std::vector<std::string> unknown;
  std::function<void(const YAML::Node&, const std::string&)> walk = [&](const YAML::Node& node,
                                                                        const std::string& path) {
    for (auto it = node.begin(); it != node.end(); ++it) {
      const std::string key = path + it->first.as<std::string>();
      if (it->second.IsMap()) {
        walk(it->second, key + ".");
      } else if (std::find(known.begin(), known.end(), key) == known.end()) {
        unknown.push_back(prefix_ + key);
      }
    }
  };
  walk(root_, "");
  if (!unknown.empty()) {
    std::string list;
    for (const auto& u : unknown) list += (list.empty() ? "'" : ", '") + u + "'";
    throw ConfigError(source_ + ": unknown key(s) " + list + " (misspelt?)");
  }
}

}  // namespace legwheel
