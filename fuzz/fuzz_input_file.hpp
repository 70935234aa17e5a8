// Shared by the fuzz targets: the parsers read files, so each input is written to one file per
// process, and an error message is checked against the readers' contract (one line that starts
// with the file's name and a colon).
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

#include <unistd.h>

namespace ahqp::fuzz {

/// A file named `name` in a folder of this process under the temporary directory.
inline const std::filesystem::path& input_path(const std::string& name) {
  static const std::filesystem::path path = [&] {
    const std::filesystem::path dir =
        std::filesystem::temp_directory_path() / ("ahqp-fuzz-" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    return dir / name;
  }();
  return path;
}

inline void write_input(const std::filesystem::path& path, const std::uint8_t* data,
                        std::size_t size) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
}

/// Aborts (a finding for libFuzzer) when `message` breaks the error contract.
inline void check_error_message(std::string_view message, std::string_view file_prefix) {
  const bool one_line =
      message.find('\n') == std::string_view::npos && message.find('\r') == std::string_view::npos;
  const bool names_file = message.substr(0, file_prefix.size()) == file_prefix &&
                          message.size() > file_prefix.size() && message[file_prefix.size()] == ':';
  if (!one_line || !names_file) {
    std::fprintf(stderr,
                 "error message breaks the contract (one line, starting with '%.*s:'):\n%.*s\n",
                 static_cast<int>(file_prefix.size()), file_prefix.data(),
                 static_cast<int>(message.size()), message.data());
    std::abort();
  }
}

}  // namespace ahqp::fuzz
