#pragma once
// Helpers shared by the experiment tests: CSV lines and rows with the timing columns blanked.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "sweep/runner.h"

namespace vfsd::sweep {

inline std::vector<std::string> read_lines(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  return lines;
}

/// CSV rows with the timing columns blanked.
inline std::vector<std::string> rows_without_timings(const std::filesystem::path& csv) {
  const auto lines = read_lines(csv);
  std::vector<std::string> out;
  if (lines.empty()) return out;
  std::vector<std::string> header;
  {
    std::stringstream ss(lines[0]);
    for (std::string c; std::getline(ss, c, ',');) header.push_back(c);
  }
  const auto& timing = csv_timing_columns();
  for (std::size_t i = 0; i < lines.size(); ++i) {
    std::vector<std::string> fields;
    std::string f;
    bool quoted = false;
    for (char ch : lines[i]) {
      if (ch == '"') quoted = !quoted;
      if (ch == ',' && !quoted) {
        fields.push_back(f);
        f.clear();
      } else {
        f += ch;
      }
    }
    fields.push_back(f);
    std::string row;
    for (std::size_t k = 0; k < fields.size(); ++k) {
      const bool t = k < header.size() && std::find(timing.begin(), timing.end(), header[k]) != timing.end();
      row += (k ? "," : "") + (t && i > 0 ? std::string("T") : fields[k]);
    }
    out.push_back(row);
  }
  return out;
}


}  // namespace vfsd::sweep
