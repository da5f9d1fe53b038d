//! @file batch.cpp
//! sbmpo-plan batch SCENARIO.yaml... [--shard K/N]: many scenarios, one results row each, in
//! input order. The output plan (io/output_plan.hpp) is made before anything is planned: the
//! results file against EVERY scenario given and every mesh they name, in or out of the shard
//! (io/scenario_inputs.hpp lists the meshes without planning). Rows are written as soon as they
//! and every row before them are done; a signal keeps the rows finished so far.

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <map>
#include <new>
#include <string>
#include <utility>
#include <vector>

#include <unistd.h>

#include "modes.hpp"
#include "ordered_rows.hpp"
#include "plan_step.hpp"
#include "progress.hpp"
#include "sbmpo/io/batch_csv.hpp"
#include "sbmpo/io/output_plan.hpp"
#include "stderr_lines.hpp"

namespace sbmpo::app {

namespace {

struct BatchRow {
  std::string line;   //!< the CSV row, newline included
  std::string error;  //!< printed on stderr when the row is written
  bool solved = false, invalid = false, oom = false;
};

BatchRow make_row(const std::string& path, const std::string& name, const char* status, const std::string& error,
                  bool oom) {
  BatchRow row;
  row.line = io::batch_row(path, name, status, nullptr, error);
  row.error = error;
  row.invalid = !oom;
  row.oom = oom;
  return row;
}

BatchRow plan_one(Planner& planner, const std::string& path, const std::string* stream_text, const BatchArgs& a) {
  const Clock::time_point start = Clock::now();
  try {
    io::LoadedScenario s;
    try {
      if (stream_text != nullptr) {
        s = io::parse_scenario(*stream_text, path, ".");
      } else {
        s = io::read_scenario(path);
      }
    } catch (const io::ScenarioError& e) {
      return make_row(path, "", "invalid", e.what(), false);
    }
    if (a.seed) s.problem.planner.seed = *a.seed;
    const PlanRun run = plan_scenario(planner, s, start, nullptr);
    if (run.kind == PlanRun::Kind::Invalid) return make_row(path, s.problem.name, "invalid", run.error, false);
    if (run.kind == PlanRun::Kind::OutOfMemory) return make_row(path, s.problem.name, "out_of_memory", run.error, true);
    BatchRow row;
    row.line = io::batch_row(path, s.problem.name, run.summary.status, &run.summary, "");
    row.solved = run.summary.solved;
    return row;
  } catch (const std::bad_alloc&) {
    return make_row(path, "", "out_of_memory", path + ": out of memory", true);
  }
}

}  // namespace

int run_batch(const BatchArgs& a) {
  if (a.files.empty()) usage_error("batch: no scenario files given");
  const std::string out = a.out.empty() ? "-" : a.out;
  io::OutputPlan plan;
  int i_out = -1;
  if (const std::string err = plan.add_output("--out", out, &i_out); !err.empty()) fail(err);
  // Every scenario given is an input, and so is every mesh each names: the shard does not matter.
  std::map<std::string, std::string> stream_texts;  // scenarios read from a stream, read once
  for (const std::string& f : a.files) plan.add_input("the scenario", f);
  if (const std::string clash = plan.check(); !clash.empty()) fail(clash);
  for (const std::string& f : a.files) {
    std::string text;
    add_mesh_inputs(plan, prescan_meshes(f, &text));
    if (scenario_is_stream(f)) stream_texts[f] = std::move(text);
  }
  if (const std::string clash = plan.check(); !clash.empty()) fail(clash);

  std::vector<std::string> mine;
  for (std::size_t i = static_cast<std::size_t>(a.shard_k); i < a.files.size(); i += static_cast<std::size_t>(a.shard_n))
    mine.push_back(a.files[i]);
  if (mine.empty()) {
    say("sbmpo-plan: batch: shard " + std::to_string(a.shard_k) + "/" + std::to_string(a.shard_n) + " holds no scenario (" +
        std::to_string(a.files.size()) + " given); nothing planned, nothing written");
    return kExitNoSolution;
  }

  // A signal keeps the rows finished so far (renamed into place) instead of discarding them.
  std::string werr = plan.open_stream(i_out, /*keep_on_signal=*/true);
  io::OutputWriter& writer = plan.writer(i_out);
  if (werr.empty()) werr = writer.write(io::kBatchHeader);
  if (!werr.empty()) fail(werr);
  const bool show = !a.quiet && ::isatty(2);
  std::string write_error;
  bool invalid = false, all_solved = true;
  OrderedRows<BatchRow> sink(mine.size(), [&](BatchRow& r, std::size_t done) {
    if (write_error.empty()) write_error = writer.write(r.line);
    clear_counter_line(show);
    if (!r.error.empty()) say(r.error);
    invalid = invalid || r.invalid || r.oom;
    all_solved = all_solved && r.solved;
    counter_line(show, "sbmpo-plan batch: " + std::to_string(done) + "/" + std::to_string(mine.size()) + " done");
  });
  std::atomic<std::size_t> next{0};
  auto worker = [&]() {
    Planner planner;  // one per thread, reconfigured for each scenario
    for (;;) {
      const std::size_t i = next.fetch_add(1);
      if (i >= mine.size()) return;
      const auto text = stream_texts.find(mine[i]);
      sink.put(i, plan_one(planner, mine[i], text == stream_texts.end() ? nullptr : &text->second, a));
    }
  };
  const int n_threads = std::max(1, std::min<int>(a.jobs, static_cast<int>(mine.size())));
  run_on_threads(n_threads, worker);
  clear_counter_line(show);
  std::string err = write_error;
  if (err.empty()) err = plan.commit_all();
  if (!err.empty()) fail(err);
  if (invalid) return kExitInvalid;
  return all_solved ? kExitSolved : kExitNoSolution;
}

}  // namespace sbmpo::app
