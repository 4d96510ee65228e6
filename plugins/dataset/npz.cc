#include "npz.h"

#include <array>
#include <fstream>
#include <iterator>

#include "dexwrench/error.h"
#include "dexwrench/io.h"

namespace dexwrench::dataset {
namespace {

std::uint32_t crc32(const std::string& bytes) {
  static const std::array<std::uint32_t, 256> table = [] {
    std::array<std::uint32_t, 256> t{};
    for (std::uint32_t i = 0; i < 256; ++i) {
      std::uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  std::uint32_t c = 0xFFFFFFFFu;
  for (unsigned char b : bytes) c = table[(c ^ b) & 0xFF] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

void put16(std::string& out, std::uint32_t v) {
  out += static_cast<char>(v & 0xFF);
  out += static_cast<char>((v >> 8) & 0xFF);
}
void put32(std::string& out, std::uint32_t v) {
  put16(out, v & 0xFFFF);
  put16(out, v >> 16);
}
std::uint32_t get16(const std::string& s, std::size_t at) {
  return static_cast<unsigned char>(s[at]) | static_cast<std::uint32_t>(static_cast<unsigned char>(s[at + 1])) << 8;
}
std::uint32_t get32(const std::string& s, std::size_t at) { return get16(s, at) | get16(s, at + 2) << 16; }

}  // namespace

void NpzWriter::add(const std::string& name, const std::vector<double>& data, const std::vector<std::int64_t>& shape) {
  members_.emplace_back(name + ".npy", npy_bytes(data, shape));
}

void NpzWriter::add(const std::string& name, const std::vector<float>& data, const std::vector<std::int64_t>& shape) {
  members_.emplace_back(name + ".npy", npy_bytes(data, shape));
}

namespace {
// The .npy preamble and header of `descr` and `shape`, padded to 64 bytes.
std::string npy_header(const std::string& descr, const std::vector<std::int64_t>& shape) {
  std::string dims;
  for (std::int64_t d : shape) dims += std::to_string(d) + ",";
  if (shape.size() > 1) dims.pop_back();
  std::string header = "{'descr': '" + descr + "', 'fortran_order': False, 'shape': (" + dims + "), }";
  const std::size_t total = 10 + header.size() + 1;
  header.append((64 - total % 64) % 64, ' ');
  header += '\n';
  std::string bytes = "\x93NUMPY";
  bytes += '\x01';
  bytes += '\x00';
  put16(bytes, static_cast<std::uint32_t>(header.size()));
  return bytes + header;
}
}  // namespace

void NpzWriter::add(const std::string& name, const std::vector<std::int32_t>& data,
                    const std::vector<std::int64_t>& shape) {
  std::int64_t count = 1;
  for (std::int64_t d : shape) count *= d;
  require(count == static_cast<std::int64_t>(data.size()), name + ": shape does not match the data (internal)");
  std::string bytes = npy_header("<i4", shape);
  for (std::int32_t v : data) put32(bytes, static_cast<std::uint32_t>(v));
  members_.emplace_back(name + ".npy", std::move(bytes));
}

void NpzWriter::add_strings(const std::string& name, const std::vector<std::string>& items) {
  std::size_t width = 1;
  for (const std::string& s : items) width = std::max(width, s.size());
  // UTF-32 little-endian, as numpy's '<U' dtype; the strings here are ASCII.
  std::string bytes = npy_header("<U" + std::to_string(width), {static_cast<std::int64_t>(items.size())});
  for (const std::string& s : items)
    for (std::size_t i = 0; i < width; ++i) put32(bytes, i < s.size() ? static_cast<unsigned char>(s[i]) : 0);
  members_.emplace_back(name + ".npy", std::move(bytes));
}

void NpzWriter::add_raw(const std::string& name, std::string bytes) { members_.emplace_back(name, std::move(bytes)); }

std::string NpzWriter::bytes() const {
  // Stored members: local header + data each, then the central directory and its end.
  std::string out, directory;
  for (const auto& [name, data] : members_) {
    require(data.size() < 0xFFFFFFFFu, name + ": member too large for a zip without zip64");
    const std::uint32_t crc = crc32(data), offset = static_cast<std::uint32_t>(out.size());
    const auto size = static_cast<std::uint32_t>(data.size());
    put32(out, 0x04034b50);
    put16(out, 20), put16(out, 0), put16(out, 0), put16(out, 0), put16(out, 0x21);  // version, flags, stored, time, date
    put32(out, crc), put32(out, size), put32(out, size);
    put16(out, static_cast<std::uint32_t>(name.size())), put16(out, 0);
    out += name;
    out += data;
    put32(directory, 0x02014b50);
    put16(directory, 20), put16(directory, 20), put16(directory, 0), put16(directory, 0), put16(directory, 0),
        put16(directory, 0x21);
    put32(directory, crc), put32(directory, size), put32(directory, size);
    put16(directory, static_cast<std::uint32_t>(name.size())), put16(directory, 0), put16(directory, 0);
    put16(directory, 0), put16(directory, 0), put32(directory, 0), put32(directory, offset);
    directory += name;
  }
  const auto directory_offset = static_cast<std::uint32_t>(out.size());
  out += directory;
  put32(out, 0x06054b50);
  put16(out, 0), put16(out, 0);
  put16(out, static_cast<std::uint32_t>(members_.size())), put16(out, static_cast<std::uint32_t>(members_.size()));
  put32(out, static_cast<std::uint32_t>(directory.size())), put32(out, directory_offset);
  put16(out, 0);
  return out;
}

std::map<std::string, std::string> read_npz_members(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  require(static_cast<bool>(in), path + ": cannot open file");
  const std::string s((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::map<std::string, std::string> members;
  std::size_t at = 0;
  while (at + 30 <= s.size() && get32(s, at) == 0x04034b50) {
    const std::uint32_t method = get16(s, at + 8), size = get32(s, at + 18);
    const std::uint32_t name_length = get16(s, at + 26), extra = get16(s, at + 28);
    require(method == 0, path + ": a compressed member (not written by dexwrench)");
    const std::size_t data = at + 30 + name_length + extra;
    require(data + size <= s.size(), path + ": truncated archive");
    std::string bytes = s.substr(data, size);
    require(crc32(bytes) == get32(s, at + 14), path + ": a member's checksum does not match (damaged file)");
    members[s.substr(at + 30, name_length)] = std::move(bytes);
    at = data + size;
  }
  require(at + 4 <= s.size() && get32(s, at) == 0x02014b50, path + ": not a complete .npz archive");
  return members;
}

}  // namespace dexwrench::dataset
