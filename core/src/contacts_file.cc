#include "dexwrench/contacts_file.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "dexwrench/error.h"
#include "dexwrench/pipeline.h"

namespace dexwrench {
namespace {

// Reads an array of [x, y, z] triples at `key`, naming the JSON path on error.
std::vector<double> read_triples(const nlohmann::json& doc, const std::string& key, const std::string& file) {
  const auto found = doc.find(key);
  if (found == doc.end() || !found->is_array()) throw Error(file + ": " + key + ": expected an array of [x, y, z]");
  std::vector<double> values;
  for (std::size_t i = 0; i < found->size(); ++i) {
    const auto& item = (*found)[i];
    const std::string at = file + ": " + key + "[" + std::to_string(i) + "]";
    if (!item.is_array() || item.size() != 3) throw Error(at + ": expected [x, y, z]");
    for (const auto& x : item) {
      if (!x.is_number() || !std::isfinite(x.get<double>()))
        throw Error(at + ": expected 3 finite numbers, got " + item.dump());
      values.push_back(x.get<double>());
    }
  }
  return values;
}

}  // namespace

ContactsFile parse_contacts(const std::string& text, const std::string& file) {
  const nlohmann::json doc = parse_json_text(text, file);
  if (!doc.is_object()) throw Error(file + ": expected an object with \"points\" and \"normals\"");
  ContactsFile contacts{read_triples(doc, "points", file), read_triples(doc, "normals", file)};
  const std::vector<double>& p = contacts.points;
  const std::vector<double>& n = contacts.normals;
  if (p.size() != n.size())
    throw Error(file + ": points and normals differ in count (" + std::to_string(p.size() / 3) + " points, " +
                std::to_string(n.size() / 3) + " normals)");
  const int m = contacts.count();
  if (m == 0) throw Error(file + ": points: expected at least one contact");
  for (int i = 0; i < m; ++i) {
    const double len = std::sqrt(n[3 * i] * n[3 * i] + n[3 * i + 1] * n[3 * i + 1] + n[3 * i + 2] * n[3 * i + 2]);
    if (!(std::abs(len - 1.0) <= 1e-3))
      throw Error(file + ": normals[" + std::to_string(i) + "]: expected a unit inward normal, got length " +
                  std::to_string(len));
  }
  return contacts;
}

ContactsFile read_contacts(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw Error(file + ": cannot open file" + (std::filesystem::exists(file) ? "" : " (no such file)"));
  std::stringstream text;
  text << in.rdbuf();
  if (!in.good() && !in.eof()) throw Error(file + ": cannot read file (is it a folder?)");
  return parse_contacts(text.str(), file);
}

}  // namespace dexwrench
