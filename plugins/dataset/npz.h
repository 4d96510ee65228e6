// NumPy .npz files (a zip of .npy members, stored without compression) that
// `numpy.load` reads directly, and the reading back of what this writer wrote.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace dexwrench::dataset {

class NpzWriter {
 public:
  void add(const std::string& name, const std::vector<double>& data, const std::vector<std::int64_t>& shape);
  void add(const std::string& name, const std::vector<float>& data, const std::vector<std::int64_t>& shape);
  void add(const std::string& name, const std::vector<std::int32_t>& data, const std::vector<std::int64_t>& shape);
  // Unicode strings ('<U' dtype, numpy reads them without pickle), one dimension.
  void add_strings(const std::string& name, const std::vector<std::string>& items);
  // A member that is not an array (numpy returns its bytes): e.g. "record.json".
  void add_raw(const std::string& name, std::string bytes);
  // The whole archive.
  std::string bytes() const;

 private:
  std::vector<std::pair<std::string, std::string>> members_;  // name with extension, bytes
};

// The members of an archive written by NpzWriter (stored members only); throws Error
// naming `path` when it is not one.
std::map<std::string, std::string> read_npz_members(const std::string& path);

}  // namespace dexwrench::dataset
