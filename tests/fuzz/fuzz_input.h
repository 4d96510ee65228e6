// Shared by the fuzz targets: one fuzz input holds several files, separated by a line
// "=====" (so a seed is the files one after the other), and a scratch folder to write
// them to, one per process.
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace dexwrench::fuzz {

inline std::vector<std::string> split_parts(const std::uint8_t* data, std::size_t size, std::size_t max_parts) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const std::string separator = "\n=====\n";
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (parts.size() + 1 < max_parts) {
    const std::size_t found = text.find(separator, start);
    if (found == std::string::npos) break;
    parts.push_back(text.substr(start, found - start));
    start = found + separator.size();
  }
  parts.push_back(text.substr(start));
  return parts;
}

// A folder of this process under /dev/shm (memory) or the temporary folder, removed when
// the process exits normally (the replay tests must leave nothing behind). The removal is
// the static's own destructor: an atexit handler registered while the static is being built
// would run after the static is destroyed and read a freed string (AddressSanitizer found it).
struct ScratchDir {
  std::string path;
  ScratchDir() {
    std::error_code ec;
    const std::filesystem::path base =
        std::filesystem::is_directory("/dev/shm", ec) ? "/dev/shm" : std::filesystem::temp_directory_path();
    path = (base / ("dexwrench-fuzz-" + std::to_string(::getpid()))).string();
    std::filesystem::create_directories(path);
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
};

inline const std::string& scratch_dir() {
  static const ScratchDir dir;
  return dir.path;
}

inline void write_part(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

}  // namespace dexwrench::fuzz
