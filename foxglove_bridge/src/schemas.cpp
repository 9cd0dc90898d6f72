#include "schemas.hpp"

#include <deque>
#include <regex>
#include <set>
#include <sstream>
#include <stdexcept>

namespace legwheel::foxglove {
namespace {

std::string Text(const std::string& type) {
  for (const auto& [name, text] : MessageTexts()) {
    if (name == type) return text;
  }
  throw std::invalid_argument("no message definition embedded for " + type);
}

bool IsPrimitive(const std::string& t) {
  static const std::regex kPrimitive(
      "bool|byte|char|u?int(8|16|32|64)|float(32|64)|w?string(<=\\d+)?|time|duration");
  return std::regex_match(t, kPrimitive);
}

// The complex field types of one definition, as pkg/Type (bare names are in `pkg`; Header is
// std_msgs/Header as in ROS).
std::vector<std::string> Dependencies(const std::string& pkg, const std::string& text) {
  std::vector<std::string> deps;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    line = line.substr(0, line.find('#'));
    std::istringstream fields(line);
    std::string type, name;
    if (!(fields >> type >> name) || name.find('=') != std::string::npos) continue;
    type = type.substr(0, type.find('['));
    if (IsPrimitive(type)) continue;
    const size_t msg = type.find("/msg/");
    if (msg != std::string::npos) type.erase(msg, 4);
    if (type.find('/') == std::string::npos)
      type = type == "Header" ? "std_msgs/Header" : pkg + "/" + type;
    deps.push_back(type);
  }
  return deps;
}

std::string Package(const std::string& type) { return type.substr(0, type.find('/')); }

}  // namespace

std::string Ros2Definition(const std::string& type) {
  std::string root = type;
  const size_t msg = root.find("/msg/");
  if (msg != std::string::npos) root.erase(msg, 4);
  std::string out = Text(root);
  std::set<std::string> seen{root};
  std::deque<std::string> queue;
  for (auto& d : Dependencies(Package(root), out)) queue.push_back(d);
  while (!queue.empty()) {
    const std::string dep = queue.front();
    queue.pop_front();
    if (!seen.insert(dep).second) continue;
    const std::string text = Text(dep);
    out += std::string(80, '=') + "\nMSG: " + dep + "\n" + text;
    for (auto& d : Dependencies(Package(dep), text)) queue.push_back(d);
  }
  return out;
}

}  // namespace legwheel::foxglove
