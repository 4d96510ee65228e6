// dexwrench new energy|optimizer|contact NAME: a plugin project to start from (the
// templates of tools/scaffold/, installed into share/dexwrench/scaffold/), which builds
// against the installed package and passes its tests as generated.
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "commands.h"
#include "dexwrench/error.h"
#include "dexwrench/io.h"

namespace dexwrench::cli {
namespace {

namespace fs = std::filesystem;

std::string executable_dir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string() : exe.parent_path().string();
}

// Where the templates (scaffold/) and the tasks/ and hands/ their pipelines extend are: the
// installed share/dexwrench beside the executable, else the source tree this CLI was built
// from (tools/scaffold/, tasks/, hands/).
struct DataDirs {
  std::string scaffold, data;
};
DataDirs data_dirs() {
  const std::string installed = executable_dir() + "/../share/dexwrench";
  if (fs::is_directory(installed + "/scaffold")) {
    const std::string data = fs::weakly_canonical(installed).string();
    return {data + "/scaffold", data};
  }
  return {std::string(DEXWRENCH_SOURCE_DIR) + "/tools/scaffold", DEXWRENCH_SOURCE_DIR};
}

std::string camel_case(const std::string& name) {
  std::string out;
  bool upper = true;
  for (const char c : name) {
    if (c == '_') {
      upper = true;
      continue;
    }
    out += upper ? static_cast<char>(std::toupper(static_cast<unsigned char>(c))) : c;
    upper = false;
  }
  return out;
}

std::string replace_all(std::string text, const std::string& from, const std::string& to) {
  for (std::size_t at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size()))
    text.replace(at, from.size(), to);
  return text;
}

}  // namespace

int run_new(const NewOptions& o) {
  if (o.kind != "energy" && o.kind != "optimizer" && o.kind != "contact")
    throw Error("dexwrench new: kind: expected energy, optimizer or contact, got '" + o.kind + "'");
  bool valid = !o.name.empty() && std::islower(static_cast<unsigned char>(o.name[0]));
  for (const char c : o.name) valid = valid && (std::islower(static_cast<unsigned char>(c)) || std::isdigit(static_cast<unsigned char>(c)) || c == '_');
  if (!valid)
    throw Error("dexwrench new: NAME: expected a lower-case name of letters, digits and '_' starting with a letter "
                "(the plugin becomes " + o.kind + ".NAME), got '" + o.name + "'");
  const std::string out = o.out.empty() ? o.name : o.out;
  if (fs::exists(out)) throw Error(out + ": already exists (dexwrench new writes a new folder; choose another --out)");

  const DataDirs dirs = data_dirs();
  const std::string& data = dirs.data;
  const fs::path templates = fs::path(dirs.scaffold) / o.kind;
  if (!fs::is_directory(templates)) throw Error(templates.string() + ": scaffold templates not found");
  // Written into a temporary folder, renamed at the end: never a half-written project.
  const std::string staging = out + ".tmp-new";
  fs::remove_all(staging);
  fs::create_directories(staging);
  // The kind's files, and the CMakeLists.txt that every kind shares.
  std::vector<std::pair<fs::path, std::string>> files = {{templates.parent_path() / "CMakeLists.txt.in", "CMakeLists.txt"}};
  for (const auto& entry : fs::directory_iterator(templates))
    files.push_back({entry.path(), replace_all(entry.path().filename().string(), "NAME", o.name)});
  try {
    for (const auto& [from, to] : files) {
      std::ifstream in(from, std::ios::binary);
      if (!in) throw Error(from.string() + ": cannot read the scaffold template");
      std::stringstream text;
      text << in.rdbuf();
      std::string content = replace_all(text.str(), "@NAME@", o.name);
      content = replace_all(content, "@CLASS@", camel_case(o.name));
      content = replace_all(content, "@KIND@", o.kind);
      content = replace_all(content, "@DATA@", data);
      write_file_atomic(staging + "/" + to, content);
    }
    fs::rename(staging, out);
  } catch (...) {
    std::error_code ignored;
    fs::remove_all(staging, ignored);
    throw;
  }
  // The package this CLI belongs to: the installed prefix, or the build tree (itself a package).
  const bool installed = dirs.scaffold != std::string(DEXWRENCH_SOURCE_DIR) + "/tools/scaffold";
  const std::string package = installed ? "-DCMAKE_PREFIX_PATH=" + fs::weakly_canonical(executable_dir() + "/..").string()
                                        : "-Ddexwrench_DIR=" + executable_dir();
  std::printf("wrote %s/ (%s.%s): build and test it with\n"
              "  cmake -S %s -B %s/build %s && cmake --build %s/build && ctest --test-dir %s/build\n",
              out.c_str(), o.kind.c_str(), o.name.c_str(), out.c_str(), out.c_str(), package.c_str(), out.c_str(),
              out.c_str());
  return 0;
}

}  // namespace dexwrench::cli
