// Private: turns a scene file with <include> elements into one MJCF text (see scene_composer.cpp).
#pragma once

#include <filesystem>
#include <string>

namespace ahqp::sim::detail {

/// Reads `scene_file` and replaces each <include file="..."/> (path relative to the including
/// file) by the included file's top-level content, without its <keyframe> sections: a robot file's
/// keyframes have the robot's nq, not the scene's, and MuJoCo 2.2.2 rejects them. Recursive.
/// Throws PlantSetupError naming the file (and the include) that cannot be read or parsed.
std::string compose_scene_xml(const std::filesystem::path& scene_file);

}  // namespace ahqp::sim::detail
