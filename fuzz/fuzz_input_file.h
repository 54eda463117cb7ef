#pragma once

// The fuzzers' input written to a file, for the readers that take a path:
// one file per process, in the temporary folder, rewritten for every input.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>

namespace monosl::fuzz {

inline std::string WriteInput(const uint8_t* data, size_t size, const std::string& extension) {
  const std::string path =
      (std::filesystem::temp_directory_path() / ("monosl_fuzz_" + std::to_string(::getpid()) + extension)).string();
  FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) __builtin_trap();
  if (size > 0) std::fwrite(data, 1, size, f);
  std::fclose(f);
  return path;
}

}  // namespace monosl::fuzz
