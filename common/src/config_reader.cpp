#include "legwheel/config_reader.hpp"

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <deque>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <unordered_map>
#include <unordered_set>

namespace legwheel {

struct ConfigReader::Node {
  enum class Kind { kNull, kScalar, kSequence, kMap };
  Kind kind = Kind::kNull;
  std::string scalar;
  std::vector<const Node*> items;  ///< sequence items, or map values in file order
  std::vector<std::string> keys;   ///< map keys, parallel to items
  std::vector<int> key_lines;      ///< map keys' 1-based lines, parallel to items
  std::unordered_map<std::string, std::size_t> index;  ///< map key -> position in items
  int line = 0;                                        ///< 1-based line of the node
  std::size_t expanded = 1;  ///< nodes of the subtree with aliases expanded (saturating)
  bool open = false;         ///< container still being parsed (an alias to it is recursive)
};

struct ConfigReader::Document {
  std::deque<Node> nodes;  // stable addresses
  const Node* root = nullptr;
};

namespace {

using Node = ConfigReader::Node;
using Kind = Node::Kind;

constexpr std::size_t kMaxDepth = 256;  // nesting of maps and sequences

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

// Builds the document tree from the parser's events, refusing what the loaders cannot read
// unambiguously. Every error names the source, the line and the key path.
class TreeBuilder : public YAML::EventHandler {
 public:
  TreeBuilder(ConfigReader::Document* doc, const std::string& source)
      : doc_(*doc), source_(source) {}

  const Node* root() const { return root_; }

  void OnDocumentStart(const YAML::Mark&) override {}
  void OnDocumentEnd() override {}

  void OnNull(const YAML::Mark& mark, YAML::anchor_t anchor) override {
    if (WantsKey()) Refuse(mark, "a key is empty (null)");
    Add(NewNode(Kind::kNull, mark, anchor));
  }

  void OnAlias(const YAML::Mark& mark, YAML::anchor_t anchor) override {
    if (WantsKey()) Refuse(mark, "an alias is used as a key (keys must be plain names)");
    const Node* target = anchor < anchors_.size() ? anchors_[anchor] : nullptr;
    if (target == nullptr) Refuse(mark, "an alias refers to an anchor that is not a value");
    if (target->open) Refuse(mark, "an alias refers to a map or list that contains it");
    Add(target);
  }

  void OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                const std::string& value) override {
    if (WantsKey()) {
      TakeKey(mark, value);
      return;
    }
    Node* n = NewNode(Kind::kScalar, mark, anchor);
    n->scalar = value;
    Add(n);
  }

  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                       YAML::EmitterStyle::value) override {
    Open(Kind::kSequence, mark, anchor);
  }
  void OnSequenceEnd() override { Close(); }

  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                  YAML::EmitterStyle::value) override {
    Open(Kind::kMap, mark, anchor);
  }
  void OnMapEnd() override { Close(); }

 private:
  struct Frame {
    Node* node = nullptr;
    bool want_key = true;  // maps: the next event is a key
    std::string key;       // maps: key of the value being parsed
    int key_line = 0;
  };

  bool WantsKey() const {
    return !stack_.empty() && stack_.back().node->kind == Kind::kMap && stack_.back().want_key;
  }

  std::string Path() const {
    std::string path;
    for (const Frame& f : stack_) {
      if (f.node->kind == Kind::kMap) {
        if (!f.want_key) path += (path.empty() ? "" : ".") + f.key;
      } else {
        path += "[" + std::to_string(f.node->items.size()) + "]";
      }
    }
    return path;
  }

  [[noreturn]] void Refuse(const YAML::Mark& mark, const std::string& what) const {
    const std::string path = Path();
    throw ConfigError(source_ + ": line " + std::to_string(mark.line + 1) + ", column " +
                      std::to_string(mark.column + 1) + ": " + what +
                      (path.empty() ? "" : " (in '" + path + "')"));
  }

  void TakeKey(const YAML::Mark& mark, const std::string& key) {
    Frame& f = stack_.back();
    if (key.find('.') != std::string::npos) {
      Refuse(mark, "key '" + key +
                       "' contains '.'; write nested maps instead (a dotted key is never read)");
    }
    const auto it = f.node->index.find(key);
    if (it != f.node->index.end()) {
      Refuse(mark, "duplicate key '" + key + "' (first at line " +
                       std::to_string(f.node->key_lines[it->second]) + ")");
    }
    f.key = key;
    f.key_line = mark.line + 1;
    f.want_key = false;
  }

  Node* NewNode(Kind kind, const YAML::Mark& mark, YAML::anchor_t anchor) {
    Node& n = doc_.nodes.emplace_back();
    n.kind = kind;
    n.line = mark.line + 1;
    if (anchor != YAML::NullAnchor) {
      if (anchors_.size() <= anchor) anchors_.resize(anchor + 1, nullptr);
      anchors_[anchor] = &n;
    }
    return &n;
  }

  void Open(Kind kind, const YAML::Mark& mark, YAML::anchor_t anchor) {
    if (WantsKey()) {
      Refuse(mark, std::string("a ") + (kind == Kind::kMap ? "map" : "list") +
                       " is used as a key (complex keys are not supported; keys must be plain "
                       "names)");
    }
    if (stack_.size() >= kMaxDepth) {
      Refuse(mark, "maps and lists nested deeper than " + std::to_string(kMaxDepth));
    }
    Node* n = NewNode(kind, mark, anchor);
    n->open = true;
    marks_.push_back(mark);
    Frame f;
    f.node = n;
    stack_.push_back(f);
  }

  void Close() {
    Node* n = stack_.back().node;
    n->open = false;
    stack_.pop_back();
    marks_.pop_back();
    Add(n);
  }

  // Attaches a finished value to the open container (or makes it the root).
  void Add(const Node* value) {
    if (stack_.empty()) {
      root_ = value;
      return;
    }
    Frame& f = stack_.back();
    Node* parent = f.node;
    if (parent->kind == Kind::kMap) {
      parent->index.emplace(f.key, parent->items.size());
      parent->keys.push_back(f.key);
      parent->key_lines.push_back(f.key_line);
      f.want_key = true;
    }
    parent->items.push_back(value);
    // Saturating count of the expanded tree: an alias adds the whole subtree it names.
    parent->expanded = std::min(kMaxConfigNodes + 1, parent->expanded + value->expanded);
    if (parent->expanded > kMaxConfigNodes) {
      Refuse(marks_.back(), "the document expands to more than " + std::to_string(kMaxConfigNodes) +
                                " nodes (aliases counted expanded); refused");
    }
  }

  ConfigReader::Document& doc_;
  const std::string& source_;
  std::vector<Frame> stack_;
  std::vector<YAML::Mark> marks_;  // start of each open container
  std::vector<const Node*> anchors_;
  const Node* root_ = nullptr;
};

std::shared_ptr<const ConfigReader::Document> Parse(std::istream& in, const std::string& source) {
  auto doc = std::make_shared<ConfigReader::Document>();
  try {
    YAML::Parser parser(in);
    TreeBuilder builder(doc.get(), source);
    parser.HandleNextDocument(builder);
    doc->root = builder.root();
    TreeBuilder rest(doc.get(), source);
    if (parser.HandleNextDocument(rest)) {
      throw ConfigError(source + ": more than one YAML document (a config file holds one map)");
    }
  } catch (const YAML::Exception& e) {
    throw ConfigError(source + ": YAML parse error at line " + std::to_string(e.mark.line + 1) +
                      ", column " + std::to_string(e.mark.column + 1) + ": " + e.msg);
  }
  if (doc->root == nullptr || doc->root->kind != Kind::kMap) {
    throw ConfigError(source + ": expected a map of keys at the top level");
  }
  return doc;
}

// yaml-cpp's own scalar conversion (the rules every config was always read with).
template <class T>
bool Convert(const Node* n, T* out) {
  if (n->kind != Kind::kScalar) return false;
  try {
    *out = YAML::Node(n->scalar).as<T>();
    return true;
  } catch (const YAML::Exception&) {
    return false;
  }
}

}  // namespace

ConfigReader::ConfigReader(std::shared_ptr<const Document> doc, const Node* root,
                           std::string source, std::string prefix)
    : doc_(std::move(doc)), root_(root), source_(std::move(source)), prefix_(std::move(prefix)) {}

ConfigReader ConfigReader::FromFile(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (!fs::exists(st)) throw ConfigError(path + ": cannot open config file (no such file)");
  if (fs::is_directory(st)) throw ConfigError(path + ": is a directory, expected a YAML file");
  if (!fs::is_regular_file(st)) throw ConfigError(path + ": not a regular file");
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw ConfigError(path + ": cannot open config file (" + std::strerror(errno) + ")");
  }
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw ConfigError(path + ": cannot read config file");
  std::istringstream stream(text.str());
  auto doc = Parse(stream, path);
  const Node* root = doc->root;
  return ConfigReader(std::move(doc), root, path, "");
}

ConfigReader ConfigReader::FromString(const std::string& text, const std::string& source) {
  std::istringstream stream(text);
  auto doc = Parse(stream, source);
  const Node* root = doc->root;
  return ConfigReader(std::move(doc), root, source, "");
}

const ConfigReader::Node* ConfigReader::Find(const std::string& key) const {
  const Node* node = root_;
  for (const std::string& part : SplitKey(key)) {
    if (node->kind != Kind::kMap) return nullptr;
    const auto it = node->index.find(part);
    if (it == node->index.end()) return nullptr;
    node = node->items[it->second];
  }
  return node;
}

void ConfigReader::Fail(const std::string& key, const std::string& what) const {
  const Node* n = Find(key);
  const std::string line = n ? " (line " + std::to_string(n->line) + ")" : "";
  throw ConfigError(source_ + ": key '" + prefix_ + key + "'" + line + ": " + what);
}

bool ConfigReader::Has(const std::string& key) const { return Find(key) != nullptr; }

double ConfigReader::Number(const std::string& key, double min, double max) const {
  const Node* n = Find(key);
  if (!n) Fail(key, "missing (number in " + Range(min, max) + ")");
  double v = 0.0;
  if (!Convert(n, &v)) Fail(key, "expected a number in " + Range(min, max));
  if (!std::isfinite(v) || v < min || v > max) {
    Fail(key, "value " + n->scalar + " is outside the allowed range " + Range(min, max));
  }
  return v;
}

double ConfigReader::Number(const std::string& key, double min, double max, double fallback) const {
  return Has(key) ? Number(key, min, max) : fallback;
}

long ConfigReader::Integer(const std::string& key, long min, long max) const {
  const Node* n = Find(key);
  const std::string range = Range(static_cast<double>(min), static_cast<double>(max));
  if (!n) Fail(key, "missing (integer in " + range + ")");
  long v = 0;
  if (!Convert(n, &v)) Fail(key, "expected an integer in " + range);
  if (v < min || v > max)
    Fail(key, "value " + n->scalar + " is outside the allowed range " + range);
  return v;
}

long ConfigReader::Integer(const std::string& key, long min, long max, long fallback) const {
  return Has(key) ? Integer(key, min, max) : fallback;
}

bool ConfigReader::Bool(const std::string& key) const {
  const Node* n = Find(key);
  if (!n) Fail(key, "missing (true or false)");
  bool v = false;
  if (!Convert(n, &v)) {
    Fail(key, "value '" + (n->kind == Kind::kScalar ? n->scalar : std::string("?")) +
                  "' is not a boolean (true or false)");
  }
  return v;
}

bool ConfigReader::Bool(const std::string& key, bool fallback) const {
  return Has(key) ? Bool(key) : fallback;
}

std::string ConfigReader::String(const std::string& key,
                                 const std::vector<std::string>& allowed) const {
  const Node* n = Find(key);
  std::string choices;
  for (const auto& a : allowed) choices += (choices.empty() ? "" : ", ") + a;
  if (!n) Fail(key, allowed.empty() ? "missing (string)" : "missing (one of " + choices + ")");
  if (n->kind != Kind::kScalar) Fail(key, "expected a string");
  const std::string& v = n->scalar;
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
  const Node* n = Find(key);
  const std::string what = (size ? "a list of " + std::to_string(size) : std::string("a list of")) +
                           " numbers in " + Range(min, max);
  if (!n) Fail(key, "missing (" + what + ")");
  if (n->kind != Kind::kSequence || (size && n->items.size() != size) || n->items.empty()) {
    Fail(key, "expected " + what);
  }
  std::vector<double> out;
  for (size_t i = 0; i < n->items.size(); ++i) {
    double v = 0.0;
    if (!Convert(n->items[i], &v)) {
      Fail(key, "element " + std::to_string(i) + " is not a number; expected " + what);
    }
    if (!std::isfinite(v) || v < min || v > max) {
      Fail(key, "element " + std::to_string(i) + " = " + n->items[i]->scalar +
                    " is outside the allowed range " + Range(min, max));
    }
    out.push_back(v);
  }
  return out;
}

ConfigReader ConfigReader::Section(const std::string& key) const {
  const Node* n = Find(key);
  if (!n) Fail(key, "missing section");
  if (n->kind != Kind::kMap) Fail(key, "expected a map of keys");
  return ConfigReader(doc_, n, source_, prefix_ + key + ".");
}

void ConfigReader::RejectUnknownKeys(const std::vector<std::string>& known) const {
  const std::unordered_set<std::string> known_set(known.begin(), known.end());
  constexpr size_t kListed = 20;
  std::vector<std::string> unknown;
  size_t unknown_count = 0;
  // Depth-first in file order; the depth is bounded by the parser (kMaxDepth).
  auto walk = [&](const auto& self, const Node* node, const std::string& path) -> void {
    for (size_t i = 0; i < node->items.size(); ++i) {
      const std::string key = path + node->keys[i];
      if (node->items[i]->kind == Kind::kMap) {
        self(self, node->items[i], key + ".");
      } else if (known_set.count(key) == 0) {
        ++unknown_count;
        if (unknown.size() < kListed) unknown.push_back(prefix_ + key);
      }
    }
  };
  walk(walk, root_, "");
  if (unknown_count == 0) return;
  std::string list;
  for (const auto& u : unknown) list += (list.empty() ? "'" : ", '") + u + "'";
  if (unknown_count > unknown.size()) {
    list += " and " + std::to_string(unknown_count - unknown.size()) + " more";
  }
  throw ConfigError(source_ + ": unknown key(s) " + list + " (misspelt?)");
}

}  // namespace legwheel
