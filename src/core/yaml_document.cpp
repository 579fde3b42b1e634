#include "yaml_document.h"

#include <fstream>
#include <sstream>
#include <stdexcept>

namespace sorts {
namespace detail {

std::string read_text_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open config file");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

YAML::Node yaml_section(const std::string& text, const std::string& source, const std::string& section) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(source + ": not valid YAML: " + e.what());
  }
  if (!root.IsMap()) throw std::runtime_error(source + ": expected a YAML map");
  if (!root[section]) return root;
  if (!root[section].IsMap()) throw std::runtime_error(source + ": '" + section + "' is not a map");
  return root[section];
}

}  // namespace detail
}  // namespace sorts
