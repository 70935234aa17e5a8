#include "scene_composer.hpp"

#include <ahqp/sim/plant_status.hpp>

#include <fstream>
#include <regex>
#include <sstream>

namespace ahqp::sim::detail {

namespace {

std::string read_text(const std::filesystem::path& file, const std::string& context) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw PlantSetupError(context + "cannot read '" + file.string() + "'");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// Everything between the <mujoco ...> start tag and </mujoco>, without <keyframe> sections.
std::string body_of_included(const std::string& text, const std::filesystem::path& file) {
  static const std::regex root_open(R"(<mujoco(\s[^>]*)?>)");
  std::smatch open;
  if (!std::regex_search(text, open, root_open)) {
    throw PlantSetupError("included file '" + file.string() + "': no <mujoco> root element");
  }
  const std::size_t begin = open.position(0) + open.length(0);
  const std::size_t end = text.rfind("</mujoco>");
  if (end == std::string::npos || end < begin) {
    throw PlantSetupError("included file '" + file.string() + "': no closing </mujoco>");
  }
  std::string inner = text.substr(begin, end - begin);
  static const std::regex keyframe(R"(<keyframe(\s[^>]*)?>[\s\S]*?</keyframe>|<keyframe\s*/>)");
  return std::regex_replace(inner, keyframe, "");
}

std::string expand(const std::string& text, const std::filesystem::path& dir, int depth,
                   const std::filesystem::path& file) {
  if (depth > 16) throw PlantSetupError("'" + file.string() + "': includes nested too deeply");
  static const std::regex include(R"re(<include\s+file\s*=\s*"([^"]*)"\s*/>)re");
  std::string out;
  auto it = std::sregex_iterator(text.begin(), text.end(), include);
  std::size_t last = 0;
  for (; it != std::sregex_iterator(); ++it) {
    const std::smatch& m = *it;
    out.append(text, last, m.position(0) - last);
    const std::filesystem::path included = dir / m[1].str();
    const std::string included_text =
        read_text(included, "'" + file.string() + "': <include file=\"" + m[1].str() + "\">: ");
    out += expand(body_of_included(included_text, included), included.parent_path(), depth + 1,
                  included);
    last = m.position(0) + m.length(0);
  }
  out.append(text, last, std::string::npos);
  return out;
}

}  // namespace

std::string compose_scene_xml(const std::filesystem::path& scene_file) {
  const std::string text = read_text(scene_file, "scene file: ");
  return expand(text, scene_file.parent_path(), 0, scene_file);
}

}  // namespace ahqp::sim::detail
