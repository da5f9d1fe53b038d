#pragma once
//! @file merge.hpp
//! sbmpo-plan merge DIR1 DIR2 ... --out DIR (merge.cpp): the --closed-loop --shard K/N outputs
//! of one campaign merged into one campaign folder, statistics recomputed.

#include <string>
#include <vector>

namespace sbmpo::app {

struct MergeArgs {
  std::vector<std::string> dirs;  //!< the shards' --out folders
  std::string out;                //!< the merged campaign's folder
  bool allow_partial = false;     //!< --partial: merge even when some runs are missing
  bool quiet = false;
};

int run_merge(const MergeArgs& a);

}  // namespace sbmpo::app
