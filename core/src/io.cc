#include "dexwrench/io.h"

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <regex>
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
