#include "legwheel/config_schema.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "legwheel/units.hpp"

namespace legwheel {
namespace {

// Shortest decimal text that reads back as the same double (15 digits when that is exact).
std::string Num(double v) {
  std::ostringstream os;
  os.precision(15);
  os << v;
  if (std::stod(os.str()) != v) {
    os.str("");
    os.precision(17);
    os << v;
  }
  return os.str();
}

std::string RangeText(double min, double max) { return "[" + Num(min) + ", " + Num(max) + "]"; }

std::string Join(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

// The allowed range of an angle field in radians: the images of the degree bounds, so every
// value loaded from a file in [min_deg, max_deg] passes.
bool AngleInRange(double value_rad, double min_deg, double max_deg) {
  return std::isfinite(value_rad) && value_rad >= DegToRad(min_deg) &&
         value_rad <= DegToRad(max_deg);
}

}  // namespace

bool LoadVisitor::Wanted(const ConfigKey& key) {
  known_.emplace_back(key.path);
  if (r_.Has(key.path)) return true;
  if (key.required && missing_.empty()) {
    missing_ = r_.source() + ": key '" + key.path + "': missing (required)";
  }
  return false;
}

void LoadVisitor::Finish() const {
  try {
    r_.RejectUnknownKeys(known_);
  } catch (const ConfigError& e) {
    if (missing_.empty()) throw;
    throw ConfigError(missing_ + "; " + e.what());
  }
  if (!missing_.empty()) throw ConfigError(missing_);
}

void LoadVisitor::Number(const ConfigKey& key, double& value, double min, double max) {
  if (Wanted(key)) value = r_.Number(key.path, min, max);
}

void LoadVisitor::Angle(const ConfigKey& key, double& value_rad, double min_deg, double max_deg) {
  if (Wanted(key)) value_rad = DegToRad(r_.Number(key.path, min_deg, max_deg));
}

void LoadVisitor::Integer(const ConfigKey& key, long& value, long min, long max) {
  if (Wanted(key)) value = r_.Integer(key.path, min, max);
}

void LoadVisitor::Bool(const ConfigKey& key, bool& value) {
  if (Wanted(key)) value = r_.Bool(key.path);
}

void LoadVisitor::Text(const ConfigKey& key, std::string& value) {
  if (Wanted(key)) value = r_.String(key.path);
}

void LoadVisitor::Choice(const ConfigKey& key, std::string& value,
                         const std::vector<std::string>& allowed) {
  if (Wanted(key)) value = r_.String(key.path, allowed);
}

void LoadVisitor::Numbers(const ConfigKey& key, double* values, std::size_t size, double min,
                          double max) {
  if (!Wanted(key)) return;
  const std::vector<double> v = r_.Numbers(key.path, size, min, max);
  for (std::size_t i = 0; i < size; ++i) values[i] = v[i];
}

namespace {

[[noreturn]] void OutOfRange(const std::string& what, const ConfigKey& key,
                             const std::string& value, const std::string& range) {
  const std::string unit = *key.unit ? std::string(" ") + key.unit : "";
  throw ConfigError(what + ": key '" + key.path + "': value " + value +
                    " is outside the allowed range " + range + unit);
}

}  // namespace

void RangeCheckVisitor::Number(const ConfigKey& key, double& value, double min, double max) {
  if (!std::isfinite(value) || value < min || value > max) {
    OutOfRange(what_, key, Num(value), RangeText(min, max));
  }
}

void RangeCheckVisitor::Angle(const ConfigKey& key, double& value_rad, double min_deg,
                              double max_deg) {
  if (!AngleInRange(value_rad, min_deg, max_deg)) {
    OutOfRange(what_, key, Num(RadToDeg(value_rad)), RangeText(min_deg, max_deg));
  }
}

void RangeCheckVisitor::Integer(const ConfigKey& key, long& value, long min, long max) {
  if (value < min || value > max) {
    OutOfRange(what_, key, std::to_string(value),
               "[" + std::to_string(min) + ", " + std::to_string(max) + "]");
  }
}

void RangeCheckVisitor::Choice(const ConfigKey& key, std::string& value,
                               const std::vector<std::string>& allowed) {
  for (const auto& a : allowed) {
    if (a == value) return;
  }
  OutOfRange(what_, key, "'" + value + "'", Join(allowed));
}

void RangeCheckVisitor::Numbers(const ConfigKey& key, double* values, std::size_t size, double min,
                                double max) {
  for (std::size_t i = 0; i < size; ++i) {
    if (!std::isfinite(values[i]) || values[i] < min || values[i] > max) {
      OutOfRange(what_, key, "[" + std::to_string(i) + "] = " + Num(values[i]),
                 RangeText(min, max));
    }
  }
}

ConfigFieldInfo& DescribeVisitor::Add(const ConfigKey& key) {
  ConfigFieldInfo& f = fields_.emplace_back();
  f.path = key.path;
  f.unit = key.unit;
  f.doc = key.doc;
  f.required = key.required;
  return f;
}

void DescribeVisitor::Number(const ConfigKey& key, double& value, double min, double max) {
  ConfigFieldInfo& f = Add(key);
  f.numbers = {value};
  f.value_text = Num(value);
  f.range_text = RangeText(min, max);
  f.min = min;
  f.max = max;
}

void DescribeVisitor::Angle(const ConfigKey& key, double& value_rad, double min_deg,
                            double max_deg) {
  ConfigFieldInfo& f = Add(key);
  f.numbers = {value_rad};
  f.value_text = Num(RadToDeg(value_rad));
  f.range_text = RangeText(min_deg, max_deg);
  f.min = min_deg;
  f.max = max_deg;
}

void DescribeVisitor::Integer(const ConfigKey& key, long& value, long min, long max) {
  ConfigFieldInfo& f = Add(key);
  f.numbers = {static_cast<double>(value)};
  f.value_text = std::to_string(value);
  f.range_text = "[" + std::to_string(min) + ", " + std::to_string(max) + "]";
  f.min = static_cast<double>(min);
  f.max = static_cast<double>(max);
}

void DescribeVisitor::Bool(const ConfigKey& key, bool& value) {
  ConfigFieldInfo& f = Add(key);
  f.numbers = {value ? 1.0 : 0.0};
  f.value_text = value ? "true" : "false";
  f.range_text = "true / false";
}

void DescribeVisitor::Text(const ConfigKey& key, std::string& value) {
  ConfigFieldInfo& f = Add(key);
  f.text = value;
  f.value_text = value;
  f.range_text = "text";
}

void DescribeVisitor::Choice(const ConfigKey& key, std::string& value,
                             const std::vector<std::string>& allowed) {
  ConfigFieldInfo& f = Add(key);
  f.text = value;
  f.value_text = value;
  f.range_text = Join(allowed);
}

void DescribeVisitor::Numbers(const ConfigKey& key, double* values, std::size_t size, double min,
                              double max) {
  ConfigFieldInfo& f = Add(key);
  f.numbers.assign(values, values + size);
  for (std::size_t i = 0; i < size; ++i) f.value_text += (i ? ", " : "[") + Num(values[i]);
  f.value_text += "]";
  f.range_text = std::to_string(size) + " x " + RangeText(min, max);
  f.min = min;
  f.max = max;
}

const ConfigFieldInfo& FindField(const std::vector<ConfigFieldInfo>& fields,
                                 const std::string& path) {
  for (const ConfigFieldInfo& f : fields) {
    if (f.path == path) return f;
  }
  throw std::logic_error("no config key '" + path + "' among the visited fields");
}

std::vector<std::string> ConfigFieldDifferences(const std::vector<ConfigFieldInfo>& a,
                                                const std::vector<ConfigFieldInfo>& b) {
  std::vector<std::string> out;
  for (const ConfigFieldInfo& fa : a) {
    const ConfigFieldInfo* fb = nullptr;
    for (const ConfigFieldInfo& f : b) {
      if (f.path == fa.path) fb = &f;
    }
    if (fb == nullptr) {
      out.push_back(fa.path + ": only in the first");
    } else if (fa.numbers != fb->numbers || fa.text != fb->text) {
      out.push_back(fa.path + ": " + fa.value_text + " != " + fb->value_text);
    }
  }
  for (const ConfigFieldInfo& fb : b) {
    bool found = false;
    for (const ConfigFieldInfo& f : a) found = found || f.path == fb.path;
    if (!found) out.push_back(fb.path + ": only in the second");
  }
  return out;
}

std::string ConfigFieldTable(const std::vector<ConfigFieldInfo>& fields,
                             bool show_required_values) {
  std::string out = "| key | default | range | unit | meaning |\n|---|---|---|---|---|\n";
  for (const ConfigFieldInfo& f : fields) {
    const std::string value = !f.required            ? f.value_text
                              : show_required_values ? f.value_text + " (required)"
                                                     : std::string("required");
    out += "| `" + f.path + "` | " + value + " | " + f.range_text + " | " + f.unit + " | " + f.doc +
           " |\n";
  }
  return out;
}

}  // namespace legwheel
