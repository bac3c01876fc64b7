#include "sweep/cells.h"

#include <algorithm>
#include <cstdio>
#include <string>

#include "core/errors.h"

namespace vfsd::sweep {

std::vector<Cell> enumerate_cells(const ExperimentSpec& spec) {
  std::vector<Cell> cells;
  for (std::size_t s = 0; s < spec.scenarios.size(); ++s) {
    const auto& entry = spec.scenarios[s];
    for (std::size_t m = 0; m < spec.methods.size(); ++m) {
      const auto& name = spec.methods[m].name;
      if (!entry.methods.empty() && std::find(entry.methods.begin(), entry.methods.end(), name) == entry.methods.end())
        continue;
      for (std::size_t a = 0; a < spec.amounts.size(); ++a) {
        Cell c;
        c.index = static_cast<int>(cells.size());
        c.scenario = static_cast<int>(s);
        c.method = static_cast<int>(m);
        c.amount_index = static_cast<int>(a);
        c.amount = spec.amounts[a];
        char buf[64];
        std::snprintf(buf, sizeof buf, "%04d", c.index);
        char amt[64];
        std::snprintf(amt, sizeof amt, "%.4f", c.amount);
        c.id = std::string(buf) + "-" + entry.label + "-" + name + "-a" + amt;
        cells.push_back(std::move(c));
      }
    }
  }
  return cells;
}

Shard parse_shard(const std::string& text) {
  const auto bad = [&](const std::string& why) -> Shard {
    VFSD_THROW(InvalidInput, "--shard '", text, "': ", why);
  };
  const auto slash = text.find('/');
  if (slash == std::string::npos || slash == 0 || slash + 1 == text.size()) return bad("expected i/n, e.g. 0/4");
  auto parse_int = [&](const std::string& s) {
    if (s.size() > 9 || !std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; }))
      bad("expected i/n with non-negative integers, e.g. 0/4");
    return std::stoi(s);
  };
  Shard sh;
  sh.index = parse_int(text.substr(0, slash));
  sh.count = parse_int(text.substr(slash + 1));
  if (sh.count < 1) return bad("n must be >= 1");
  if (sh.index >= sh.count) return bad(detail::concat("i must be in [0, ", sh.count, ")"));
  return sh;
}

std::vector<Cell> shard_cells(const std::vector<Cell>& cells, const Shard& shard) {
  VFSD_CHECK(shard.count >= 1 && shard.index >= 0 && shard.index < shard.count, "shard_cells: bad shard ",
             shard.index, "/", shard.count);
  std::vector<Cell> out;
  for (const auto& c : cells)
    if (c.index % shard.count == shard.index) out.push_back(c);
  return out;
}

}  // namespace vfsd::sweep
