/// \file input_file.cpp
/// Bounded reads of input files.
#include "biped7/io/input_file.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>

#include <sys/stat.h>

#include "biped7/core/error.hpp"

namespace biped7 {

std::string read_input_file(const std::string& path, const std::string& parameter, std::size_t limit) {
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode))
    throw Error(parameter, path, parameter + " = " + path + " is a directory, must name a file");
  const std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (!file)
    throw Error(parameter, path,
                parameter + " = " + path + ": cannot open the file for reading: " + std::strerror(errno));
  std::string text;
  char buffer[1 << 16];
  for (;;) {
    const std::size_t n = std::fread(buffer, 1, sizeof buffer, file.get());
    if (n == 0) break;
    if (text.size() + n > limit)
      throw Error(parameter, path,
                  parameter + " = " + path + " is larger than an input may be (" + std::to_string(limit >> 20) +
                      " MiB)");
    text.append(buffer, n);
  }
  if (std::ferror(file.get()))
    throw Error(parameter, path, parameter + " = " + path + ": read failed: " + std::strerror(errno));
  return text;
}

}  // namespace biped7
