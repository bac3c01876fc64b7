#pragma once
/// \file cells.h
/// The cells of an experiment: every (scenario, method, amount) combination in a fixed order
/// (scenario-major, then method, then amount, as written in the file), and `--shard i/n` subsets.

#include <string>
#include <vector>

#include "sweep/experiment_spec.h"

namespace vfsd::sweep {

struct Cell {
  int index = 0;            ///< position in the full enumeration (0-based); stable for a given file
  int scenario = 0;         ///< index into spec.scenarios
  int method = 0;           ///< index into spec.methods
  int amount_index = 0;     ///< index into spec.amounts
  double amount = 0.0;
  std::string id;           ///< "0007-cylinder_bend90-membrane-a0.5000": file name of its JSON record
};

/// Every cell, in order. A scenario entry with a "methods" subset contributes only those methods.
std::vector<Cell> enumerate_cells(const ExperimentSpec& spec);

/// A shard "i/n": cells whose index ≡ i (mod n), 0 ≤ i < n. Round-robin keeps every shard's mix of
/// scenarios and methods (hence its runtime) balanced.
struct Shard {
  int index = 0;
  int count = 1;
};

/// Parses "i/n". \throw InvalidInput "--shard 'TEXT': ..." for anything else or i ∉ [0, n).
Shard parse_shard(const std::string& text);

/// The cells of `shard`, in order.
std::vector<Cell> shard_cells(const std::vector<Cell>& cells, const Shard& shard);

}  // namespace vfsd::sweep
