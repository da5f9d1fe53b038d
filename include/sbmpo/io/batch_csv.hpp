#pragma once
//! @file batch_csv.hpp
//! The results CSV of `sbmpo-plan batch`: one row per scenario, header kBatchHeader. A row that
//! was not planned (invalid, out of memory) has EMPTY metric cells, never a fake 0; its error
//! column holds the one-line message. Also the CSV cell helpers the campaign files share.

#include <cstdio>
#include <string>

#include "sbmpo/io/summary_json.hpp"
#include "sbmpo/io/text.hpp"

namespace sbmpo::io {

//! A CSV cell: terminal-safe, quoted when it holds a comma, a quote or a line break.
inline std::string csv_field(const std::string& raw) {
  const std::string s = terminal_safe(raw);
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) {
    if (c == '"') q += '"';
    q += c;
  }
  return q + "\"";
}

//! A number cell (%.10g).
inline std::string csv_num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

inline constexpr const char* kBatchHeader =
    "scenario,name,status,path_length_m,duration_s,delta_v_mps,planning_time_s,iterations,nodes,error\n";

//! One row: `sum` is the planned scenario's summary, nullptr for a row that was not planned.
inline std::string batch_row(const std::string& path, const std::string& name, const std::string& status,
                             const PlanSummary* sum, const std::string& error) {
  std::string row = csv_field(path) + ',' + csv_field(name) + ',' + csv_field(status) + ',';
  if (sum != nullptr) {
    row += csv_num(sum->metrics.path_length_m) + ',' + csv_num(sum->metrics.duration_s) + ',' +
           csv_num(sum->metrics.delta_v_mps) + ',' + csv_num(sum->planning_time_s) + ',' +
           std::to_string(sum->iterations) + ',' + std::to_string(sum->nodes) + ',';
  } else {
    row += ",,,,,,";
  }
  return row + csv_field(error) + '\n';
}

}  // namespace sbmpo::io
