#pragma once
//! @file modes.hpp
//! The modes of sbmpo-plan, one file each: single.cpp (one scenario), batch.cpp (many, in rows,
//! sharded), campaign.cpp (the closed-loop Monte Carlo campaign). main.cpp parses the arguments
//! into these structs and calls one of them; each returns the exit code.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace sbmpo::app {

struct SingleArgs {
  std::string scenario, out, summary, plot;
  bool partial = false, quiet = false;
  std::optional<std::uint64_t> seed;
};

struct BatchArgs {
  std::vector<std::string> files;
  std::string out;
  int jobs = 1, shard_k = 0, shard_n = 1;
  bool quiet = false;
  std::optional<std::uint64_t> seed;
};

struct ClosedLoopArgs {
  std::string scenario, out_dir;
  int jobs = 1, shard_k = 0, shard_n = 1;
  bool open_loop = false, quiet = false;
  std::optional<int> run_index;
  std::optional<std::uint64_t> seed;  //!< --seed: the campaign's seed (closed_loop.seed) and the planner's
};

int run_single(const SingleArgs& a);
int run_batch(const BatchArgs& a);
int run_closed_loop(const ClosedLoopArgs& a);

}  // namespace sbmpo::app
