// Error messages of the file readers (robot limits, scenarios, controller configuration) stay on
// one line.
#pragma once

#include <string>

namespace ahqp::robot {

/// `text` with every control character replaced by '?': a carriage return or newline quoted from
/// a file, or yaml-cpp's "unknown escape character: <newline>", cannot break the message apart.
std::string one_line(std::string text);

}  // namespace ahqp::robot
