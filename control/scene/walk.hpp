// Internal: the `walk:` generator of scene files, which expands a straight walk into the
// alternating double/single-support stance list (so a 10 m walk stays one line of YAML).
#pragma once

#include <yaml-cpp/yaml.h>

#include <string>

#include "control/scene/scene.hpp"

namespace corniche::scene::detail {

/// Appends the stances of one `walk:` map to scene.stances (terrain must already be read).
/// Feet start side by side around `from`, step forward alternately by at most `step_length`,
/// and end side by side around `to`; each foot lands on the named surface (or, with
/// `surface: auto`, on the highest terrain top face under it). The first double-support
/// stance is skipped when it equals the previous stance of the sequence.
void expand_walk(const YAML::Node& node, const std::string& file, const std::string& key,
                 Scene& scene);

}  // namespace corniche::scene::detail
