// Small, dependency-free readers for the mesh formats users bring: OBJ, STL (ascii
// and binary) and PLY (ascii and binary little-endian). Each reader only takes what
// a closed triangle mesh needs (positions and faces) and skips everything else.
#include <algorithm>
#include <array>
#include <bit>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string_view>
#include <unordered_map>

#include "dexwrench/error.h"
#include "dexwrench/mesh.h"
#include "dexwrench/mesh_clean.h"
#include "dexwrench/progress.h"

namespace dexwrench {
namespace {

// ---- text helpers -------------------------------------------------------------

// Splits text into lines (without '\n' or '\r'), one call at a time.
class LineReader {
 public:
  explicit LineReader(std::string_view text) : text_(text) {}
  // False at the end of the text.
  bool next(std::string_view& line) {
    if (position_ >= text_.size()) return false;
    std::size_t end = text_.find('\n', position_);
    if (end == std::string_view::npos) end = text_.size();
    line = text_.substr(position_, end - position_);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    position_ = end + 1;
    ++line_number_;
    return true;
  }
  int line_number() const { return line_number_; }
  // Bytes consumed so far (where the next line starts).
  std::size_t position() const { return std::min(position_, text_.size()); }

 private:
  std::string_view text_;
  std::size_t position_ = 0;
  int line_number_ = 0;
};

// Whitespace-separated tokens of a line, into a buffer reused across lines.
void split_tokens(std::string_view line, std::vector<std::string_view>& tokens) {
  tokens.clear();
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    const std::size_t start = i;
    while (i < line.size() && !std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    if (i > start) tokens.push_back(line.substr(start, i - start));
  }
}

// Locale-independent number parsing; false unless the whole token is a number.
bool parse_double(std::string_view token, double& value) {
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  const auto [end, error] = std::from_chars(token.data(), token.data() + token.size(), value);
  return error == std::errc() && end == token.data() + token.size();
}

bool parse_int(std::string_view token, std::int64_t& value) {
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  const auto [end, error] = std::from_chars(token.data(), token.data() + token.size(), value);
  return error == std::errc() && end == token.data() + token.size();
}

std::string lower(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return text;
}

// "FILE: line N: " for messages about one line.
std::string at_line(const std::string& path, int line_number) {
  return path + ": line " + std::to_string(line_number) + ": ";
}

// A number as short text ("4", "2.5") for messages.
std::string number_text(double value) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.17g", value);
  return text;
}

// A token of the file, quoted for a message: bytes that are not printable ASCII as \xNN (a
// binary file read as text would otherwise put raw bytes on the terminal), at most 40 of them.
std::string quoted(std::string_view token) {
  constexpr std::size_t kMost = 40;
  std::string text = "'";
  for (std::size_t i = 0; i < std::min(token.size(), kMost); ++i) {
    const unsigned char c = static_cast<unsigned char>(token[i]);
    if (c >= 0x20 && c < 0x7f) {
      text += static_cast<char>(c);
    } else {
      char hex[5];
      std::snprintf(hex, sizeof(hex), "\\x%02X", c);
      text += hex;
    }
  }
  return text + (token.size() > kMost ? "'..." : "'");
}

// Messages are only built on failure: the loops below run once per line of big files.
[[noreturn]] void fail_at(const std::string& path, int line_number, const std::string& what) {
  throw Error(at_line(path, line_number) + what);
}

// Adds a polygon as a fan of triangles around its first corner.
void add_fan(const std::vector<std::int64_t>& polygon, std::vector<std::int32_t>& triangles) {
  for (std::size_t k = 1; k + 1 < polygon.size(); ++k) {
    triangles.push_back(static_cast<std::int32_t>(polygon[0]));
    triangles.push_back(static_cast<std::int32_t>(polygon[k]));
    triangles.push_back(static_cast<std::int32_t>(polygon[k + 1]));
  }
}

// Vertex indices are int32 in TriangleMesh.
void require_index_range(std::int64_t vertex_count, const std::string& path) {
  require(vertex_count <= std::numeric_limits<std::int32_t>::max(),
          path + ": too many vertices (" + std::to_string(vertex_count) + ")");
}

// ---- binary helpers -----------------------------------------------------------

// Reads little-endian values from a byte buffer, whatever the host's byte order.
std::uint64_t read_le_bits(const unsigned char* bytes, int size) {
  std::uint64_t bits = 0;
  for (int i = size - 1; i >= 0; --i) bits = (bits << 8) | bytes[i];
  return bits;
}

std::uint32_t read_le_u32(const unsigned char* bytes) {
  return static_cast<std::uint32_t>(read_le_bits(bytes, 4));
}

float read_le_float(const unsigned char* bytes) { return std::bit_cast<float>(read_le_u32(bytes)); }

// ---- vertex merging (STL stores every triangle's corners separately) ------------

struct PointHash {
  std::size_t operator()(const std::array<double, 3>& p) const {
    std::size_t hash = 0;
    for (double x : p) {
      hash ^= std::hash<std::uint64_t>()(std::bit_cast<std::uint64_t>(x)) + 0x9e3779b97f4a7c15ull +
              (hash << 6) + (hash >> 2);
    }
    return hash;
  }
};

// Collects triangles corner by corner, giving identical positions one index.
class VertexWelder {
 public:
  explicit VertexWelder(TriangleMesh& mesh) : mesh_(mesh) {}
  void add_triangle(const std::array<std::array<double, 3>, 3>& corners) {
    std::array<std::int32_t, 3> indices{};
    for (int k = 0; k < 3; ++k) indices[k] = index_of(corners[k]);
    // Welding can collapse sliver triangles onto an edge; they carry no surface.
    if (indices[0] == indices[1] || indices[1] == indices[2] || indices[2] == indices[0]) return;
    mesh_.triangles.insert(mesh_.triangles.end(), indices.begin(), indices.end());
  }

 private:
  std::int32_t index_of(std::array<double, 3> p) {
    for (double& x : p) x += 0.0;  // -0 and +0 are the same point
    auto [it, inserted] = index_.try_emplace(p, static_cast<std::int32_t>(mesh_.vertex_count()));
    if (inserted) mesh_.vertices.insert(mesh_.vertices.end(), p.begin(), p.end());
    return it->second;
  }
  TriangleMesh& mesh_;
  std::unordered_map<std::array<double, 3>, std::int32_t, PointHash> index_;
};

// ---- OBJ ------------------------------------------------------------------------

// One corner of an `f` line: "7", "7/2", "7//3" or "7/2/3"; negative counts back.
std::int64_t parse_obj_corner(std::string_view token, std::int64_t vertex_count,
                              const std::string& path, int line_number) {
  const std::string_view index_text = token.substr(0, token.find('/'));
  std::int64_t index = 0;
  if (!parse_int(index_text, index) || index == 0) {
    fail_at(path, line_number, "bad face corner '" + std::string(token) + "'");
  }
  const std::int64_t zero_based = index > 0 ? index - 1 : vertex_count + index;
  if (zero_based < 0 || zero_based >= vertex_count) {
    fail_at(path, line_number,
            "vertex index " + std::to_string(index) + " out of range (" +
                std::to_string(vertex_count) + " vertices so far)");
  }
  return zero_based;
}

// Files above this size show a progress line while they are read (MB).
constexpr std::size_t kProgressBytes = std::size_t(32) << 20;

TriangleMesh parse_obj(std::string_view text, const std::string& path) {
  TriangleMesh mesh;
  LineReader lines(text);
  std::string_view line;
  std::vector<std::int64_t> polygon;
  std::vector<std::string_view> tokens;
  // Heavy files: a progress line in MB, and room for the arrays up front.
  const bool heavy = text.size() >= kProgressBytes;
  Progress progress("reading " + std::filesystem::path(path).filename().string() + " (MB)",
                    static_cast<std::int64_t>(text.size() >> 20), !heavy);
  std::size_t reported = 0;
  if (heavy) {
    mesh.vertices.reserve(text.size() / 40 * 3);
    mesh.triangles.reserve(text.size() / 40 * 6);
  }
  std::int64_t face_lines = 0;
  while (lines.next(line)) {
    if (heavy && (lines.position() >> 20) > reported) {
      progress.advance(static_cast<std::int64_t>((lines.position() >> 20) - reported));
      reported = lines.position() >> 20;
    }
    // Comments run to the end of the line.
    line = line.substr(0, line.find('#'));
    split_tokens(line, tokens);
    if (tokens.empty()) continue;
    const int line_number = lines.line_number();

    if (tokens[0] == "v") {
      // Position, with an optional w we ignore.
      if (tokens.size() < 4) fail_at(path, line_number, "expected 3 coordinates");
      for (int k = 1; k <= 3; ++k) {
        double x = 0;
        if (!parse_double(tokens[k], x)) {
          fail_at(path, line_number,
                  "expected 3 coordinates, got " + quoted(tokens[k]));
        }
        mesh.vertices.push_back(x);
      }
    } else if (tokens[0] == "f") {
      // A polygon, fan-triangulated.
      if (tokens.size() < 4) fail_at(path, line_number, "a face needs at least 3 vertices");
      polygon.clear();
      for (std::size_t k = 1; k < tokens.size(); ++k) {
        polygon.push_back(parse_obj_corner(tokens[k], mesh.vertex_count(), path, line_number));
      }
      add_fan(polygon, mesh.triangles);
      ++face_lines;
    }
    // Normals, texture coordinates, groups, materials and lines are not needed.
  }
  progress.finish();
  require_index_range(mesh.vertex_count(), path);
  require(face_lines > 0, path + ": no faces ('f' lines) among " + std::to_string(lines.line_number()) +
                              " lines (" + std::to_string(mesh.vertex_count()) +
                              " vertices): a point cloud or a file of another kind");
  return mesh;
}

// ---- STL ------------------------------------------------------------------------

bool looks_like_binary_stl(std::string_view data) {
  if (data.size() < 84) return false;
  const std::uint64_t count = read_le_u32(reinterpret_cast<const unsigned char*>(data.data()) + 80);
  return data.size() == 84 + 50 * count;
}

TriangleMesh parse_binary_stl(std::string_view data) {
  // 80-byte header, uint32 count, then per triangle: normal, 3 corners (float32), uint16.
  const auto* bytes = reinterpret_cast<const unsigned char*>(data.data());
  const std::uint32_t count = read_le_u32(bytes + 80);
  TriangleMesh mesh;
  VertexWelder welder(mesh);
  for (std::uint32_t t = 0; t < count; ++t) {
    const unsigned char* record = bytes + 84 + 50 * static_cast<std::size_t>(t);
    std::array<std::array<double, 3>, 3> corners{};
    for (int c = 0; c < 3; ++c) {
      for (int k = 0; k < 3; ++k) corners[c][k] = read_le_float(record + 12 + 12 * c + 4 * k);
    }
    welder.add_triangle(corners);
  }
  return mesh;
}

TriangleMesh parse_ascii_stl(std::string_view text, const std::string& path) {
  TriangleMesh mesh;
  VertexWelder welder(mesh);
  LineReader lines(text);
  std::string_view line;
  std::array<std::array<double, 3>, 3> corners{};
  int corner_count = 0;
  std::vector<std::string_view> tokens;
  while (lines.next(line)) {
    split_tokens(line, tokens);
    if (tokens.empty()) continue;
    const int line_number = lines.line_number();
    if (tokens[0] == "vertex") {
      // A corner of the current facet.
      if (tokens.size() != 4) fail_at(path, line_number, "expected 3 coordinates");
      if (corner_count == 3) fail_at(path, line_number, "a facet has more than 3 vertices");
      for (int k = 0; k < 3; ++k) {
        if (!parse_double(tokens[k + 1], corners[corner_count][k])) {
          fail_at(path, line_number,
                  "expected 3 coordinates, got " + quoted(tokens[k + 1]));
        }
      }
      ++corner_count;
    } else if (tokens[0] == "endloop") {
      // The facet is complete.
      if (corner_count != 3) {
        fail_at(path, line_number,
                "a facet has " + std::to_string(corner_count) + " vertices, expected 3");
      }
      welder.add_triangle(corners);
      corner_count = 0;
    }
    // solid, facet normal, outer loop, endfacet, endsolid carry nothing we need.
  }
  require(corner_count == 0, path + ": unexpected end of file inside a facet");
  require_index_range(mesh.vertex_count(), path);
  return mesh;
}

TriangleMesh parse_stl(std::string_view data, const std::string& path) {
  // Binary files may also start with "solid", so the size test comes first.
  if (looks_like_binary_stl(data)) return parse_binary_stl(data);
  const std::string_view head = data.substr(0, std::min<std::size_t>(data.size(), 512));
  const std::size_t first = head.find_first_not_of(" \t\r\n");
  if (first != std::string_view::npos && head.substr(first, 5) == "solid") {
    return parse_ascii_stl(data, path);
  }
  require(data.size() >= 84,
          path + ": too short for a binary STL (" + std::to_string(data.size()) + " bytes)");
  const std::uint32_t count = read_le_u32(reinterpret_cast<const unsigned char*>(data.data()) + 80);
  throw Error(path + ": binary STL header says " + std::to_string(count) + " triangles (" +
              std::to_string(84 + 50 * static_cast<std::uint64_t>(count)) +
              " bytes), but the file has " + std::to_string(data.size()) + " bytes");
}

// ---- PLY ------------------------------------------------------------------------

enum class PlyType { kInt8, kUint8, kInt16, kUint16, kInt32, kUint32, kFloat32, kFloat64 };

bool parse_ply_type(std::string_view name, PlyType& type) {
  static const std::pair<std::string_view, PlyType> kNames[] = {
      {"char", PlyType::kInt8},      {"int8", PlyType::kInt8},       {"uchar", PlyType::kUint8},
      {"uint8", PlyType::kUint8},    {"short", PlyType::kInt16},     {"int16", PlyType::kInt16},
      {"ushort", PlyType::kUint16},  {"uint16", PlyType::kUint16},   {"int", PlyType::kInt32},
      {"int32", PlyType::kInt32},    {"uint", PlyType::kUint32},     {"uint32", PlyType::kUint32},
      {"float", PlyType::kFloat32},  {"float32", PlyType::kFloat32}, {"double", PlyType::kFloat64},
      {"float64", PlyType::kFloat64}};
  for (const auto& [text, value] : kNames) {
    if (name == text) {
      type = value;
      return true;
    }
  }
  return false;
}

int ply_type_size(PlyType type) {
  switch (type) {
    case PlyType::kInt8:
    case PlyType::kUint8:
      return 1;
    case PlyType::kInt16:
    case PlyType::kUint16:
      return 2;
    case PlyType::kInt32:
    case PlyType::kUint32:
    case PlyType::kFloat32:
      return 4;
    case PlyType::kFloat64:
      return 8;
  }
  return 0;
}

// Decodes one little-endian binary value of any PLY type as a double.
double decode_ply_value(const unsigned char* bytes, PlyType type) {
  const std::uint64_t bits = read_le_bits(bytes, ply_type_size(type));
  switch (type) {
    case PlyType::kInt8:
      return static_cast<std::int8_t>(bits);
    case PlyType::kUint8:
      return static_cast<std::uint8_t>(bits);
    case PlyType::kInt16:
      return static_cast<std::int16_t>(bits);
    case PlyType::kUint16:
      return static_cast<std::uint16_t>(bits);
    case PlyType::kInt32:
      return static_cast<std::int32_t>(bits);
    case PlyType::kUint32:
      return static_cast<std::uint32_t>(bits);
    case PlyType::kFloat32:
      return std::bit_cast<float>(static_cast<std::uint32_t>(bits));
    case PlyType::kFloat64:
      return std::bit_cast<double>(bits);
  }
  return 0;
}

struct PlyProperty {
  std::string name;
  bool is_list = false;
  PlyType count_type = PlyType::kUint8;  // lists only
  PlyType value_type = PlyType::kFloat32;
};

struct PlyElement {
  std::string name;
  std::int64_t count = 0;
  std::vector<PlyProperty> properties;
};

struct PlyHeader {
  bool binary = false;
  std::vector<PlyElement> elements;
  std::size_t body_offset = 0;  // first byte after "end_header\n"
  int body_first_line = 0;      // line number of the first body line (ascii)
};

PlyHeader parse_ply_header(std::string_view data, const std::string& path) {
  PlyHeader header;
  LineReader lines(data);
  std::string_view line;
  require(lines.next(line) && line == "ply", path + ": not a PLY file (first line is not 'ply')");
  bool have_format = false;
  std::vector<std::string_view> tokens;
  while (true) {
    require(lines.next(line), path + ": PLY header has no 'end_header'");
    split_tokens(line, tokens);
    if (tokens.empty()) continue;
    const std::string where = at_line(path, lines.line_number());
    const std::string_view keyword = tokens[0];

    if (keyword == "end_header") {
      break;
    } else if (keyword == "format") {
      // Byte order and encoding of the body.
      require(tokens.size() >= 2,
              where + "expected 'format ascii 1.0' or 'format binary_little_endian 1.0'");
      if (tokens[1] == "ascii") {
        header.binary = false;
      } else if (tokens[1] == "binary_little_endian") {
        header.binary = true;
      } else {
        throw Error(where + "unsupported PLY format '" + std::string(tokens[1]) +
                    "' (expected ascii or binary_little_endian)");
      }
      have_format = true;
    } else if (keyword == "element") {
      // A new element and how many items it has.
      std::int64_t count = 0;
      require(tokens.size() == 3 && parse_int(tokens[2], count) && count >= 0,
              where + "expected 'element NAME COUNT'");
      header.elements.push_back({std::string(tokens[1]), count, {}});
    } else if (keyword == "property") {
      // A scalar or list property of the latest element.
      require(!header.elements.empty(), where + "property before any element");
      PlyProperty property;
      if (tokens.size() == 5 && tokens[1] == "list") {
        property.is_list = true;
        require(parse_ply_type(tokens[2], property.count_type) &&
                    parse_ply_type(tokens[3], property.value_type),
                where + "unknown property type in '" + std::string(line) + "'");
        property.name = tokens[4];
      } else {
        require(tokens.size() == 3 && parse_ply_type(tokens[1], property.value_type),
                where + "expected 'property TYPE NAME' or 'property list COUNT_TYPE TYPE NAME'");
        property.name = tokens[2];
      }
      header.elements.back().properties.push_back(property);
    }
    // comment and obj_info lines are skipped.
  }
  require(have_format, path + ": PLY header has no 'format' line");
  header.body_offset = lines.position();
  header.body_first_line = lines.line_number() + 1;
  return header;
}

// Reads the values of one element item, property by property, from either encoding.
class PlyBodyReader {
 public:
  PlyBodyReader(std::string_view data, const PlyHeader& header, const std::string& path)
      : data_(data),
        binary_(header.binary),
        path_(path),
        offset_(header.body_offset),
        lines_(data.substr(header.body_offset)),
        first_line_(header.body_first_line) {}

  // Starts the next item (ascii: the next non-empty line).
  void begin_item(const PlyElement& element, std::int64_t item) {
    element_ = &element;
    item_ = item;
    if (binary_) return;
    std::string_view line;
    do {
      if (!lines_.next(line)) fail_end_of_data();
      split_tokens(line, tokens_);
    } while (tokens_.empty());
    next_token_ = 0;
  }

  double read(PlyType type) {
    if (binary_) {
      const int size = ply_type_size(type);
      if (offset_ + size > data_.size()) fail_end_of_data();
      const double value =
          decode_ply_value(reinterpret_cast<const unsigned char*>(data_.data()) + offset_, type);
      offset_ += size;
      return value;
    }
    if (next_token_ >= tokens_.size()) {
      throw Error(where() + "too few values for element '" + element_->name + "'");
    }
    double value = 0;
    if (!parse_double(tokens_[next_token_], value)) {
      throw Error(where() + "expected a number, got " + quoted(tokens_[next_token_]));
    }
    ++next_token_;
    return value;
  }

  // "FILE: line N: " (ascii) or "FILE: element 'face' item 12: " (binary).
  std::string where() const {
    if (!binary_) return at_line(path_, first_line_ + lines_.line_number() - 1);
    return path_ + ": element '" + element_->name + "' item " + std::to_string(item_) + ": ";
  }

 private:
  [[noreturn]] void fail_end_of_data() const {
    throw Error(path_ + ": unexpected end of file in element '" + element_->name + "' (item " +
                std::to_string(item_) + " of " + std::to_string(element_->count) + ")");
  }

  std::string_view data_;
  bool binary_;
  const std::string& path_;
  std::size_t offset_;
  LineReader lines_;
  int first_line_;
  const PlyElement* element_ = nullptr;
  std::int64_t item_ = 0;
  std::vector<std::string_view> tokens_;
  std::size_t next_token_ = 0;
};

// Index of the property called one of `names`, or -1.
int find_property(const PlyElement& element, std::initializer_list<std::string_view> names) {
  for (std::size_t i = 0; i < element.properties.size(); ++i) {
    for (std::string_view name : names) {
      if (element.properties[i].name == name) return static_cast<int>(i);
    }
  }
  return -1;
}

TriangleMesh parse_ply(std::string_view data, const std::string& path) {
  const PlyHeader header = parse_ply_header(data, path);
  PlyBodyReader body(data, header, path);
  TriangleMesh mesh;
  std::int64_t vertex_total = -1;  // from the vertex element
  std::vector<double> values;      // scalar values of one item
  std::vector<std::int64_t> polygon;

  for (const PlyElement& element : header.elements) {
    // Which properties matter for this element.
    const bool is_vertex = element.name == "vertex";
    const bool is_face = element.name == "face";
    std::array<int, 3> xyz = {find_property(element, {"x"}), find_property(element, {"y"}),
                              find_property(element, {"z"})};
    const int index_list = find_property(element, {"vertex_indices", "vertex_index"});
    if (is_vertex) {
      require(xyz[0] >= 0 && xyz[1] >= 0 && xyz[2] >= 0,
              path + ": PLY vertex element lacks x, y or z");
      require_index_range(element.count, path);
      vertex_total = element.count;
      // A header may lie about the count; the body runs out before memory does.
      mesh.vertices.reserve(3 * std::min<std::int64_t>(element.count, data.size()));
    }
    if (is_face) {
      require(index_list >= 0 && element.properties[index_list].is_list,
              path + ": PLY face element lacks a 'vertex_indices' list");
      require(vertex_total >= 0, path + ": PLY faces come before the vertices");
    }

    // Items without properties take no bytes of a binary body, so nothing bounds their count:
    // 10^18 of them would loop for years (found by fuzzing).
    if (element.properties.empty() && element.count > 0) {
      throw Error(path + ": PLY element '" + element.name + "' has " + std::to_string(element.count) +
                  " items but no properties");
    }
    for (std::int64_t item = 0; item < element.count; ++item) {
      body.begin_item(element, item);
      values.assign(element.properties.size(), 0.0);
      for (std::size_t p = 0; p < element.properties.size(); ++p) {
        const PlyProperty& property = element.properties[p];
        if (!property.is_list) {
          values[p] = body.read(property.value_type);
          continue;
        }
        // A list: its length, then its entries (kept only for the face indices).
        const double length = body.read(property.count_type);
        // Every entry takes at least a byte, so a list longer than the file is a lie.
        if (length < 0 || length != std::floor(length) || length > static_cast<double>(data.size())) {
          throw Error(body.where() + "bad list length " + number_text(length));
        }
        const bool keep = is_face && static_cast<int>(p) == index_list;
        if (keep) polygon.clear();
        for (std::int64_t k = 0; k < static_cast<std::int64_t>(length); ++k) {
          const double value = body.read(property.value_type);
          if (!keep) continue;
          if (value != std::floor(value) || value < 0 || value >= vertex_total) {
            throw Error(body.where() + "vertex index " + number_text(value) + " out of range (" +
                        std::to_string(vertex_total) + " vertices)");
          }
          polygon.push_back(static_cast<std::int64_t>(value));
        }
        if (keep) {
          if (polygon.size() < 3) throw Error(body.where() + "a face needs at least 3 vertices");
          add_fan(polygon, mesh.triangles);
        }
      }
      if (is_vertex) {
        for (int k = 0; k < 3; ++k) mesh.vertices.push_back(values[xyz[k]]);
      }
    }
  }
  return mesh;
}

// ---- file access --------------------------------------------------------------

std::string read_file(const std::string& path) {
  std::error_code error;
  require(std::filesystem::exists(path, error), path + ": no such file");
  require(!std::filesystem::is_directory(path, error), path + ": is a folder, not a mesh file");
  const auto size = std::filesystem::file_size(path, error);
  std::ifstream in(path, std::ios::binary);
  require(!error && in.good(), path + ": cannot open file");
  std::string content(size, '\0');
  in.read(content.data(), static_cast<std::streamsize>(size));
  require(in.gcount() == static_cast<std::streamsize>(size), path + ": read error");
  return content;
}

// Text encodings the readers do not take, said plainly instead of "no triangles".
// Returns the data without a UTF-8 byte-order mark. A binary STL is taken as it is (its
// 80-byte header may hold anything); PLY and ASCII STL are text up to their first line's end.
std::string_view check_encoding(std::string_view data, const std::string& path, const std::string& extension) {
  const auto byte = [&](std::size_t i) { return static_cast<unsigned char>(data[i]); };
  const auto utf16 = [&](const char* order) {
    throw Error(path + ": the file is UTF-16 text (" + std::string(order) +
                "); dexwrench reads ASCII or UTF-8 mesh files: convert it, e.g. iconv -f UTF-16 -t UTF-8 '" + path +
                "' > converted" + std::filesystem::path(path).extension().string());
  };
  if (data.size() >= 3 && byte(0) == 0xEF && byte(1) == 0xBB && byte(2) == 0xBF) return data.substr(3);
  if (extension == ".stl" && looks_like_binary_stl(data)) return data;
  if (data.size() >= 2 && byte(0) == 0xFF && byte(1) == 0xFE) utf16("little-endian, with a byte-order mark");
  if (data.size() >= 2 && byte(0) == 0xFE && byte(1) == 0xFF) utf16("big-endian, with a byte-order mark");
  // Without a mark: every other byte zero in the first characters (an OBJ's first 256
  // bytes, a PLY's or STL's first line).
  const bool obj = extension == ".obj";
  std::size_t n = std::min<std::size_t>(data.size(), obj ? 256 : 64);
  if (!obj) n = std::min(n, data.substr(0, n).find('\n') == std::string_view::npos ? n : data.substr(0, n).find('\n'));
  n &= ~std::size_t(1);
  if (n < 4) return data;
  std::size_t even_zero = 0, odd_zero = 0;
  for (std::size_t i = 0; i < n; i += 2) {
    even_zero += byte(i) == 0;
    odd_zero += byte(i + 1) == 0;
  }
  if (odd_zero * 10 >= n / 2 * 9 && even_zero == 0) utf16("little-endian");
  if (even_zero * 10 >= n / 2 * 9 && odd_zero == 0) utf16("big-endian");
  if (obj && odd_zero + even_zero > 0) {
    throw Error(path + ": the file has NUL bytes in its first " + std::to_string(n) +
                " bytes: not a text OBJ (binary data, or an encoding dexwrench does not read)");
  }
  return data;
}

}  // namespace

namespace {

// Reads, checks and cleans a mesh file's content (`path` names it in errors).
TriangleMesh parse_and_clean(std::string_view content, const std::string& extension, const std::string& path,
                             MeshCleanReport* report) {
  require(extension == ".obj" || extension == ".stl" || extension == ".ply",
          path + ": unsupported extension '" + extension + "' (expected .obj, .stl or .ply)");
  const std::string_view data = check_encoding(content, path, extension);
  TriangleMesh mesh;
  if (extension == ".obj") {
    mesh = parse_obj(data, path);
  } else if (extension == ".stl") {
    mesh = parse_stl(data, path);
  } else {
    mesh = parse_ply(data, path);
  }
  // Whatever the format, the result must be a usable mesh; then one vertex per position
  // (seams, per-corner vertices) within the stated tolerance.
  check_mesh(mesh, path);
  const MeshCleanReport cleaned = clean_mesh(mesh, kWeldTolerance);
  if (report) *report = cleaned;
  check_mesh(mesh, path);
  return mesh;
}

}  // namespace

TriangleMesh parse_mesh(std::string_view data, const std::string& extension, const std::string& path) {
  return parse_and_clean(data, extension, path, nullptr);
}

TriangleMesh load_mesh(const std::string& path) { return load_mesh(path, nullptr); }

TriangleMesh load_mesh(const std::string& path, MeshCleanReport* report) {
  // Choose the reader by extension, before touching the file.
  const std::string extension = lower(std::filesystem::path(path).extension().string());
  require(extension == ".obj" || extension == ".stl" || extension == ".ply",
          path + ": unsupported extension '" + extension + "' (expected .obj, .stl or .ply)");
  TriangleMesh mesh = parse_and_clean(read_file(path), extension, path, report);
  mesh.name = std::filesystem::path(path).stem().string();
  return mesh;
}

}  // namespace dexwrench
