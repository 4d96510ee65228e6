// Fuzz target: the contacts file of `dexwrench gws`, then the contact checks and the
// normalization that the estimator applies to what it read.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "dexwrench/contacts_file.h"
#include "dexwrench/error.h"
#include "dexwrench/gws.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const dexwrench::ContactsFile contacts = dexwrench::parse_contacts(text, "contacts.json");
    const int m = contacts.count();
    dexwrench::check_contacts(contacts.points.data(), contacts.normals.data(), m);
    const dexwrench::Normalization frame = dexwrench::normalization_of(contacts.points.data(), m, true);
    std::vector<double> normalized(3 * m);
    dexwrench::apply_normalization(frame, contacts.points.data(), m, normalized.data());
  } catch (const dexwrench::Error&) {
  }
  return 0;
}
