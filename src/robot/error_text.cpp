#include <ahqp/robot/error_text.hpp>

namespace ahqp::robot {

std::string one_line(std::string text) {
  for (char& c : text) {
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = '?';
  }
  return text;
}

}  // namespace ahqp::robot
