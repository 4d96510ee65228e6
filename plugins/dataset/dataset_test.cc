// The dataset job's pieces that need no whole process: the .npz writer and its reader, and the
// object source's one-at-a-time meshes (the process checks are dataset_check.py).
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <string>

#include "dexwrench/error.h"
#include "dexwrench/io.h"
#include "npz.h"
#include "object_procedural.h"

namespace dexwrench {
namespace {

TEST(Npz, MembersComeBackWithTheirBytesAndChecksums) {
  dataset::NpzWriter npz;
  npz.add("a", std::vector<double>{1, 2, 3, 4, 5, 6}, {2, 3});
  npz.add("i", std::vector<std::int32_t>{-1, 7}, {2});
  npz.add_strings("s", {"", "force +x"});
  npz.add_raw("record.json", "{\"index\": 3}\n");
  const std::string path = std::filesystem::temp_directory_path() / "dw_npz_test.npz";
  write_file_atomic(path, npz.bytes());
  const auto members = dataset::read_npz_members(path);
  ASSERT_EQ(members.size(), 4u);
  EXPECT_EQ(members.at("a.npy"), npy_bytes(std::vector<double>{1, 2, 3, 4, 5, 6}, {2, 3}));
  EXPECT_EQ(members.at("record.json"), "{\"index\": 3}\n");
  const std::string& s = members.at("s.npy");
  EXPECT_NE(s.find("'descr': '<U8'"), std::string::npos);
  EXPECT_NE(s.find("'shape': (2,)"), std::string::npos);
  EXPECT_EQ(s.size() % 4, 0u);
  EXPECT_EQ(members.at("i.npy").substr(members.at("i.npy").size() - 8), std::string("\xff\xff\xff\xff\x07\0\0\0", 8));

  // A file cut short (what a kill during a plain write would leave) is refused, not read.
  const std::string bytes = npz.bytes();
  const std::string cut = path + ".cut";
  write_file_atomic(cut, bytes.substr(0, bytes.size() / 2));
  EXPECT_THROW(dataset::read_npz_members(cut), Error);
  std::string flipped = bytes;
  const std::size_t at = bytes.find("\"index\"");  // inside record.json: the checksum catches it
  ASSERT_NE(at, std::string::npos);
  flipped[at + 1] = 'I';
  write_file_atomic(cut, flipped);
  EXPECT_THROW(dataset::read_npz_members(cut), Error);
  std::remove(path.c_str());
  std::remove(cut.c_str());
}

TEST(ProceduralObjects, OneAtATimeIsTheSameAsAll) {
  const Config config = Config::parse_text(R"({"count": 9, "seed": 4, "decomposition": false})",
                                           objects::ProceduralObjects::keys(), "test");
  const objects::ProceduralObjects source(config);
  const std::vector<TriangleMesh> all = source.meshes();
  ASSERT_EQ(source.count(), 9);
  for (std::int64_t i = 0; i < source.count(); ++i) {
    const TriangleMesh one = source.mesh(i);
    EXPECT_EQ(one.name, all[i].name);
    EXPECT_EQ(one.vertices, all[i].vertices);
    EXPECT_EQ(one.triangles, all[i].triangles);
  }
}

}  // namespace
}  // namespace dexwrench
