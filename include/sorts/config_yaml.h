// Loading the shared YAML config files (config/airport.yaml,
// config/primitives.yaml). C++ and Python (through sorts._core) use these
// loaders, so the numbers have one reader. Errors throw std::runtime_error
// naming the source and the offending key.
#pragma once

#include <string>

#include "sorts/airport.h"
#include "sorts/primitive_library.h"

namespace sorts {

// `text` holds a YAML document with a top-level `airport:` map (or the map
// itself, as rosparams hold it); `source` names it in error messages.
Airport airport_from_yaml(const std::string& text, const std::string& source);
Airport load_airport(const std::string& path);

// Same for a `primitives:` map; values are converted from the units in the key names to SI.
PrimitiveLibraryConfig primitive_config_from_yaml(const std::string& text, const std::string& source);
PrimitiveLibraryConfig load_primitive_config(const std::string& path);

}  // namespace sorts
