// Cell enumeration is deterministic; shards are disjoint, their union is every cell.
#include <gtest/gtest.h>

#include <set>

#include "core/errors.h"
#include "sweep/cells.h"

namespace vfsd::sweep {
namespace {

ExperimentSpec spec3x3x4() {
  return parse_experiment(R"({"name":"n","scenarios":["a.json","b.json",{"file":"c.json","methods":["m2"]}],
                              "methods":["m1","m2","m3"],"amounts":[0,0.25,0.5,1]})", "e.json");
}

TEST(Cells, EnumerationOrderAndIds) {
  const auto cells = enumerate_cells(spec3x3x4());
  ASSERT_EQ(cells.size(), 2u * 3 * 4 + 4);  // c.json only with m2
  for (std::size_t i = 0; i < cells.size(); ++i) EXPECT_EQ(cells[i].index, static_cast<int>(i));
  EXPECT_EQ(cells[0].id, "0000-a-m1-a0.0000");
  EXPECT_EQ(cells[5].id, "0005-a-m2-a0.2500");
  EXPECT_EQ(cells.back().id, "0027-c-m2-a1.0000");
  std::set<std::string> ids;
  for (const auto& c : cells) ids.insert(c.id);
  EXPECT_EQ(ids.size(), cells.size());
  const auto again = enumerate_cells(spec3x3x4());
  for (std::size_t i = 0; i < cells.size(); ++i) EXPECT_EQ(again[i].id, cells[i].id);
}

TEST(Cells, ShardsPartitionTheCells) {
  const auto cells = enumerate_cells(spec3x3x4());
  for (int n : {1, 2, 3, 5, 7, 40}) {
    std::multiset<int> seen;
    for (int i = 0; i < n; ++i) {
      const auto part = shard_cells(cells, parse_shard(std::to_string(i) + "/" + std::to_string(n)));
      const auto again = shard_cells(cells, Shard{i, n});
      ASSERT_EQ(part.size(), again.size());
      for (std::size_t k = 0; k < part.size(); ++k) EXPECT_EQ(part[k].id, again[k].id);
      for (const auto& c : part) seen.insert(c.index);
    }
    EXPECT_EQ(seen.size(), cells.size()) << n;
    for (const auto& c : cells) EXPECT_EQ(seen.count(c.index), 1u) << n;
  }
}

TEST(Cells, BadShards) {
  for (const char* s : {"", "1", "/2", "1/", "2/2", "-1/2", "0/0", "a/b", "1/2/3", "0 /2"})
    EXPECT_THROW(parse_shard(s), InvalidInput) << s;
  EXPECT_EQ(parse_shard("3/4").index, 3);
}

}  // namespace
}  // namespace vfsd::sweep
