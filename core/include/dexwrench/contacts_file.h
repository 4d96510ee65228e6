// The contacts file of `dexwrench gws`:
//   {"points": [[x,y,z], ...], "normals": [[nx,ny,nz], ...]}
// (object frame, metres, inward unit normals).
#pragma once

#include <string>
#include <vector>

namespace dexwrench {

struct ContactsFile {
  std::vector<double> points;   // [m][3]
  std::vector<double> normals;  // [m][3]
  int count() const { return static_cast<int>(points.size() / 3); }
};

// Parses and checks the text of a contacts file; errors name `file` and the JSON path.
ContactsFile parse_contacts(const std::string& text, const std::string& file);
// Reads and parses one.
ContactsFile read_contacts(const std::string& file);

}  // namespace dexwrench
