#include "dexwrench/io.h"

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <sstream>
#include <unistd.h>

#include "dexwrench/error.h"

namespace dexwrench {

void make_dirs(const std::string& path) {
  std::error_code ec;
  std::filesystem::create_directories(path, ec);
  if (ec || !std::filesystem::is_directory(path))
    throw Error(path + ": cannot create folder" + (ec ? ": " + ec.message() : std::string()));
}

void write_file_atomic(const std::string& path, const std::string& bytes) {
  const auto target = std::filesystem::path(path);
  const auto parent = target.parent_path();
  if (!parent.empty()) make_dirs(parent.string());
  const std::string temporary =
      path + ".tmp." + std::to_string(::getpid()) + "." + std::to_string(std::random_device{}());
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out) throw Error(path + ": cannot write file");
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.flush();
    if (!out) {
      std::remove(temporary.c_str());
      throw Error(path + ": write failed (disk full?)");
    }
  }
  std::error_code ec;
  std::filesystem::rename(temporary, target, ec);
  if (ec) {
    std::remove(temporary.c_str());
    throw Error(path + ": cannot rename temporary file: " + ec.message());
  }
}

namespace {

template <class T>
void write_npy_typed(const std::string& path, const std::vector<T>& data,
                     const std::vector<std::int64_t>& shape, const char* descr) {
  std::int64_t count = 1;
  std::string dims;
  for (std::int64_t d : shape) {
    count *= d;
    dims += std::to_string(d) + ",";
  }
  if (shape.size() > 1) dims.pop_back();  // (3,) keeps its comma, (3,4) does not
  if (count != static_cast<std::int64_t>(data.size()))
    throw std::logic_error("write_npy: shape does not match data size for " + path);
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
  write_file_atomic(path, bytes);
}

}  // namespace

void write_npy(const std::string& path, const std::vector<float>& data,
               const std::vector<std::int64_t>& shape) {
  write_npy_typed(path, data, shape, "<f4");
}
void write_npy(const std::string& path, const std::vector<double>& data,
               const std::vector<std::int64_t>& shape) {
  write_npy_typed(path, data, shape, "<f8");
}

std::vector<double> read_npy(const std::string& path, std::vector<std::int64_t>* shape) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot open");
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (bytes.size() < 10 || bytes.compare(0, 6, "\x93NUMPY") != 0 || bytes[6] != '\x01')
    throw Error(path + ": not a version 1 .npy file");
  const std::size_t length = static_cast<unsigned char>(bytes[8]) | (static_cast<unsigned char>(bytes[9]) << 8);
  if (bytes.size() < 10 + length) throw Error(path + ": truncated header");
  const std::string header = bytes.substr(10, length);
  if (header.find("'descr': '<f8'") == std::string::npos || header.find("'fortran_order': False") == std::string::npos)
    throw Error(path + ": expected little-endian float64 in C order");
  const std::size_t open = header.find("'shape': ("), close = header.find(')', open);
  if (open == std::string::npos || close == std::string::npos) throw Error(path + ": no shape in the header");
  std::vector<std::int64_t> dims;
  std::int64_t count = 1;
  std::stringstream list(header.substr(open + 10, close - open - 10));
  for (std::string item; std::getline(list, item, ',');) {
    if (item.find_first_not_of(' ') == std::string::npos) continue;
    dims.push_back(std::stoll(item));
    count *= dims.back();
  }
  if (bytes.size() != 10 + length + count * sizeof(double)) throw Error(path + ": data size does not match its shape");
  std::vector<double> data(count);
  std::memcpy(data.data(), bytes.data() + 10 + length, count * sizeof(double));
  if (shape) *shape = dims;
  return data;
}

}  // namespace dexwrench
