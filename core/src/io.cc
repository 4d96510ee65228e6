#include "dexwrench/io.h"

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <regex>
#include <signal.h>
#include <sstream>
#include <sys/resource.h>
#include <unistd.h>

#include "dexwrench/error.h"

namespace dexwrench {

void make_dirs(const std::string& path) {
  std::error_code ec;
  std::filesystem::create_directories(path, ec);
  if (ec || !std::filesystem::is_directory(path))
    throw Error(path + ": cannot create folder" + (ec ? ": " + ec.message() : std::string()));
}

void remove_quietly(const std::string& path) {
  std::error_code ec;
  std::filesystem::remove_all(path, ec);
}

void check_run_folder_replaceable(const std::string& dir, const std::string& where) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const std::string at = where + (where.empty() ? "" : ": ") + dir;
  if (dir.empty()) throw Error(at + ": expected a folder name");
  const fs::path target = fs::weakly_canonical(fs::absolute(dir), ec);
  const fs::path here = fs::weakly_canonical(fs::current_path(ec), ec);
  // The working folder or one above it: replacing it would delete what the user works in.
  for (fs::path p = here; !p.empty(); p = p.parent_path()) {
    if (p == target)
      throw Error(at + ": is the working folder or above it; a run folder is replaced whole, so "
                       "choose a new folder (e.g. output=results/NAME)");
    if (p == p.parent_path()) break;
  }
  const fs::file_status status = fs::symlink_status(dir, ec);
  if (status.type() == fs::file_type::not_found) return;
  if (status.type() != fs::file_type::directory)
    throw Error(at + ": exists and is not a folder; choose another output or remove it yourself");
  // An empty folder loses nothing; anything else must carry the marker.
  if (fs::is_empty(dir, ec) && !ec) return;
  if (!fs::exists(fs::path(dir) / kRunFolderMarker, ec))
    throw Error(at + ": exists and is not a dexwrench run folder (no " + kRunFolderMarker +
                " marker), so it is not replaced; choose another output or remove it yourself");
}

namespace {

// "DIR.tmp-PID-N" -> PID, 0 for the older "DIR.tmp-N", -1 for other names.
long temporary_owner(const std::string& name, const std::string& stem) {
  const std::string prefix = stem + ".tmp-";
  if (name.compare(0, prefix.size(), prefix) != 0) return -1;
  const std::string rest = name.substr(prefix.size());
  const std::size_t dash = rest.find('-');
  const std::string pid = dash == std::string::npos ? "" : rest.substr(0, dash);
  const std::string tail = dash == std::string::npos ? rest : rest.substr(dash + 1);
  if (tail.empty() || tail.find_first_not_of("0123456789") != std::string::npos) return -1;
  if (pid.empty()) return dash == std::string::npos ? 0 : -1;
  if (pid.find_first_not_of("0123456789") != std::string::npos || pid.size() > 9) return -1;
  return std::stol(pid);
}

}  // namespace

std::string begin_run_folder(const std::string& dir, const std::string& where) {
  namespace fs = std::filesystem;
  check_run_folder_replaceable(dir, where);
  const fs::path target(dir);
  fs::path parent = target.parent_path();
  if (parent.empty()) parent = ".";
  const std::string stem = target.filename().string();
  std::error_code ec;
  for (fs::directory_iterator it(parent, ec), end; !ec && it != end; it.increment(ec)) {
    const long owner = temporary_owner(it->path().filename().string(), stem);
    if (owner < 0 || !it->is_directory(ec)) continue;
    // A live process is still writing its own; the rest were left by runs that died.
    if (owner > 0 && (::kill(static_cast<pid_t>(owner), 0) == 0 || errno == EPERM)) continue;
    remove_quietly(it->path().string());
  }
  const std::string temporary =
      dir + ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(std::random_device{}() % 1000000000u);
  make_dirs(temporary);
  write_file_atomic(temporary + "/" + kRunFolderMarker,
                    "A dexwrench run folder: a later run with this output replaces it whole.\n");
  return temporary;
}

void commit_run_folder(const std::string& temporary, const std::string& dir, const std::string& where) {
  std::error_code ec;
  try {
    check_run_folder_replaceable(dir, where);
  } catch (...) {
    remove_quietly(temporary);
    throw;
  }
  // Rename the old run aside first, so that the new one takes its place in one step.
  const std::string old = temporary + ".old";
  const bool had_old = std::filesystem::exists(dir, ec);
  if (had_old) std::filesystem::rename(dir, old, ec);
  if (!ec) std::filesystem::rename(temporary, dir, ec);
  if (ec) {
    if (had_old && !std::filesystem::exists(dir)) std::filesystem::rename(old, dir);
    remove_quietly(temporary);
    throw Error(where + (where.empty() ? "" : ": ") + dir + ": cannot move the finished run into place: " +
                ec.message());
  }
  if (had_old) remove_quietly(old);
}

std::uint64_t memory_available() {
  std::uint64_t available = UINT64_MAX;
  // The system: MemAvailable of /proc/meminfo (kB).
  {
    std::ifstream meminfo("/proc/meminfo");
    std::string key;
    std::uint64_t kb = 0;
    std::string unit;
    while (meminfo >> key >> kb) {
      std::getline(meminfo, unit);
      if (key == "MemAvailable:") available = std::min<std::uint64_t>(available, kb * 1024);
    }
  }
  // Our own address space, for ulimit -v.
  std::uint64_t vm_size = 0;
  {
    std::ifstream status("/proc/self/status");
    std::string key, rest;
    std::uint64_t kb = 0;
    while (status >> key) {
      if (key == "VmSize:" && status >> kb) vm_size = kb * 1024;
      std::getline(status, rest);
    }
  }
  rlimit limit{};
  if (::getrlimit(RLIMIT_AS, &limit) == 0 && limit.rlim_cur != RLIM_INFINITY)
    available = std::min<std::uint64_t>(available, limit.rlim_cur > vm_size ? limit.rlim_cur - vm_size : 0);
  // cgroup v2: memory.max of this process's group.
  std::ifstream cgroup_file("/proc/self/cgroup");
  std::string line;
  while (std::getline(cgroup_file, line)) {
    if (line.rfind("0::", 0) != 0) continue;
    std::ifstream max_file("/sys/fs/cgroup" + line.substr(3) + "/memory.max");
    std::ifstream current_file("/sys/fs/cgroup" + line.substr(3) + "/memory.current");
    std::string max_text;
    std::uint64_t current = 0;
    if (max_file >> max_text && max_text != "max" && current_file >> current) {
      const std::uint64_t max = std::stoull(max_text);
      available = std::min<std::uint64_t>(available, max > current ? max - current : 0);
    }
  }
  return available;
}

void require_memory(double bytes, const std::string& what, const std::string& hint) {
  const std::uint64_t available = memory_available();
  if (bytes <= static_cast<double>(available)) return;
  char text[256];
  std::snprintf(text, sizeof text, "%s needs about %.1f GB of memory, but %.1f GB are available", what.c_str(),
                bytes / 1e9, static_cast<double>(available) / 1e9);
  throw Error(std::string(text) + (hint.empty() ? "" : "; " + hint));
}

namespace {

// Writes `bytes` to a new temporary file beside `path` and returns its name.
std::string write_temporary(const std::string& path, const std::string& bytes) {
  const auto parent = std::filesystem::path(path).parent_path();
  if (!parent.empty()) make_dirs(parent.string());
  const std::string temporary =
      path + ".tmp." + std::to_string(::getpid()) + "." + std::to_string(std::random_device{}());
  std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
  if (!out) throw Error(path + ": cannot write file");
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  out.flush();
  out.close();
  if (!out) {
    std::remove(temporary.c_str());
    throw Error(path + ": write failed (disk full?)");
  }
  return temporary;
}

}  // namespace

void write_file_atomic(const std::string& path, const std::string& bytes) {
  write_files_atomic({{path, bytes}});
}

void write_files_atomic(const std::vector<std::pair<std::string, std::string>>& files) {
  std::vector<std::string> temporaries;
  try {
    for (const auto& [path, bytes] : files) temporaries.push_back(write_temporary(path, bytes));
  } catch (...) {
    for (const std::string& t : temporaries) std::remove(t.c_str());
    throw;
  }
  for (std::size_t i = 0; i < files.size(); ++i) {
    std::error_code ec;
    std::filesystem::rename(temporaries[i], files[i].first, ec);
    if (ec) {
      // Renames within one folder fail only on odd file systems; take back what was moved.
      for (std::size_t j = i; j < files.size(); ++j) std::remove(temporaries[j].c_str());
      for (std::size_t j = 0; j < i; ++j) std::remove(files[j].first.c_str());
      throw Error(files[i].first + ": cannot rename temporary file: " + ec.message());
    }
  }
}

namespace {

template <class T>
std::string npy_typed(const std::vector<T>& data, const std::vector<std::int64_t>& shape, const char* descr) {
  std::int64_t count = 1;
  std::string dims;
  for (std::int64_t d : shape) {
    count *= d;
    dims += std::to_string(d) + ",";
  }
  if (shape.size() > 1) dims.pop_back();  // (3,) keeps its comma, (3,4) does not
  if (count != static_cast<std::int64_t>(data.size()))
    throw std::logic_error("npy_bytes: shape does not match data size");
  std::string header = std::string("{'descr': '") + descr +
                       "', 'fortran_order': False, 'shape': (" + dims + "), }";
  // Magic (6) + version (2) + header length (2) + header, padded to 64 bytes with '\n'.
  const std::size_t unpadded = 10 + header.size() + 1;
  header += std::string((64 - unpadded % 64) % 64, ' ') + "\n";
  std::string bytes = "\x93NUMPY";
  bytes += '\x01';
  bytes += '\x00';
  const auto length = static_cast<std::uint16_t>(header.size());
  bytes += static_cast<char>(length & 0xff);
  bytes += static_cast<char>(length >> 8);
  bytes += header;
  bytes.append(reinterpret_cast<const char*>(data.data()), data.size() * sizeof(T));
  return bytes;
}

}  // namespace

std::string npy_bytes(const std::vector<float>& data, const std::vector<std::int64_t>& shape) {
  return npy_typed(data, shape, "<f4");
}
std::string npy_bytes(const std::vector<double>& data, const std::vector<std::int64_t>& shape) {
  return npy_typed(data, shape, "<f8");
}
void write_npy(const std::string& path, const std::vector<float>& data,
               const std::vector<std::int64_t>& shape) {
  write_file_atomic(path, npy_bytes(data, shape));
}
void write_npy(const std::string& path, const std::vector<double>& data,
               const std::vector<std::int64_t>& shape) {
  write_file_atomic(path, npy_bytes(data, shape));
}

namespace {

// Items of type T at `bytes` as doubles.
template <typename T>
void convert(const char* bytes, std::int64_t count, std::vector<double>& out) {
  out.resize(count);
  for (std::int64_t i = 0; i < count; ++i) {
    T v;
    std::memcpy(&v, bytes + i * sizeof(T), sizeof(T));
    out[i] = static_cast<double>(v);
  }
}

}  // namespace

std::vector<double> read_npy(const std::string& path, std::vector<std::int64_t>* shape) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot open (missing?)");
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (bytes.size() < 10 || bytes.compare(0, 6, "\x93NUMPY") != 0) throw Error(path + ": not a .npy file");

  // Header: version, length (2 bytes in v1, 4 in v2/v3), then a Python dict literal.
  const int major = static_cast<unsigned char>(bytes[6]);
  std::size_t header_len = 0, offset = 0;
  if (major == 1) {
    header_len = static_cast<unsigned char>(bytes[8]) | static_cast<unsigned char>(bytes[9]) << 8;
    offset = 10;
  } else if (major == 2 || major == 3) {
    if (bytes.size() < 12) throw Error(path + ": truncated .npy header");
    for (int i = 0; i < 4; ++i) header_len |= static_cast<std::size_t>(static_cast<unsigned char>(bytes[8 + i])) << (8 * i);
    offset = 12;
  } else {
    throw Error(path + ": unsupported .npy version " + std::to_string(major));
  }
  if (offset + header_len > bytes.size()) throw Error(path + ": truncated .npy header");
  const std::string header = bytes.substr(offset, header_len);
  offset += header_len;

  std::smatch m;
  if (!std::regex_search(header, m, std::regex("'descr'\\s*:\\s*'([^']*)'")))
    throw Error(path + ": .npy header without 'descr'");
  const std::string descr = m[1];
  if (std::regex_search(header, m, std::regex("'fortran_order'\\s*:\\s*True")))
    throw Error(path + ": Fortran-order arrays are not supported");
  if (!std::regex_search(header, m, std::regex("'shape'\\s*:\\s*\\(([^)]*)\\)")))
    throw Error(path + ": .npy header without 'shape'");
  std::vector<std::int64_t> dims_out;
  std::vector<double> values;
  const std::string dims = m[1];
  std::int64_t count = 1;
  const std::regex number("[0-9]+");
  for (std::sregex_iterator it(dims.begin(), dims.end(), number), end; it != end; ++it) {
    dims_out.push_back(std::stoll(it->str()));
    count *= dims_out.back();
  }

  // The data, by dtype (little-endian or byte-sized only).
  const char order = descr.empty() ? '?' : descr[0];
  const std::string kind = descr.size() > 1 ? descr.substr(1) : "";
  if (order == '>' && kind != "b1" && kind != "u1" && kind != "i1")
    throw Error(path + ": big-endian dtype '" + descr + "' is not supported");
  static const struct {
    const char* kind;
    std::size_t size;
  } kSizes[] = {{"f4", 4}, {"f8", 8}, {"i1", 1}, {"i2", 2}, {"i4", 4}, {"i8", 8},
                {"u1", 1}, {"u2", 2}, {"u4", 4}, {"u8", 8}, {"b1", 1}};
  std::size_t item = 0;
  for (const auto& s : kSizes)
    if (kind == s.kind) item = s.size;
  if (item == 0) throw Error(path + ": unsupported dtype '" + descr + "'");
  if (bytes.size() - offset < static_cast<std::size_t>(count) * item)
    throw Error(path + ": truncated data (" + std::to_string(bytes.size() - offset) + " bytes for " +
                std::to_string(count) + " items of " + descr + ")");
  const char* data = bytes.data() + offset;
  if (kind == "f4") convert<float>(data, count, values);
  else if (kind == "f8") convert<double>(data, count, values);
  else if (kind == "i1") convert<std::int8_t>(data, count, values);
  else if (kind == "i2") convert<std::int16_t>(data, count, values);
  else if (kind == "i4") convert<std::int32_t>(data, count, values);
  else if (kind == "i8") convert<std::int64_t>(data, count, values);
  else if (kind == "u1" || kind == "b1") convert<std::uint8_t>(data, count, values);
  else if (kind == "u2") convert<std::uint16_t>(data, count, values);
  else if (kind == "u4") convert<std::uint32_t>(data, count, values);
  else convert<std::uint64_t>(data, count, values);
  if (shape) *shape = dims_out;
  return values;
}


}  // namespace dexwrench
