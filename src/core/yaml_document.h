// Private helpers of the YAML config loaders (config_yaml.cpp,
// planner_config_yaml.cpp): reading a file and finding a section, with errors
// that name the source. Not installed.
#pragma once

#include <string>

#include <yaml-cpp/yaml.h>

namespace sorts {
namespace detail {

// The whole text of a config file; throws std::runtime_error("PATH: cannot open ...").
std::string read_text_file(const std::string& path);

// The map under `section` of a YAML document, or the document itself when it
// has no such key (rosparam namespaces hold the section's map directly).
// Throws std::runtime_error naming `source` for invalid YAML or non-maps.
YAML::Node yaml_section(const std::string& text, const std::string& source, const std::string& section);

}  // namespace detail
}  // namespace sorts
