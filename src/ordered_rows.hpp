#pragma once
//! @file ordered_rows.hpp
//! Rows produced by worker threads in any order, emitted in input order as soon as every
//! earlier row is done (batch results, a campaign's runs.csv): a row that finishes early waits
//! in memory for the slower ones before it, so memory holds at most the rows in flight.

#include <cstddef>
#include <functional>
#include <mutex>
#include <optional>
#include <thread>
#include <utility>
#include <vector>

namespace sbmpo::app {

template <class Row>
class OrderedRows {
 public:
  //! `emit(row, done)` is called for each row in order, under the lock; `done` counts the rows
  //! finished so far (for a progress counter).
  OrderedRows(std::size_t n, std::function<void(Row&, std::size_t)> emit) : rows_(n), emit_(std::move(emit)) {}
  void put(std::size_t i, Row row) {
    const std::lock_guard<std::mutex> lock(m_);
    rows_[i] = std::move(row);
    ++done_;
    while (next_ < rows_.size() && rows_[next_]) {
      emit_(*rows_[next_], done_);
      rows_[next_].reset();
      ++next_;
    }
  }

 private:
  std::mutex m_;
  std::vector<std::optional<Row>> rows_;
  std::function<void(Row&, std::size_t)> emit_;
  std::size_t next_ = 0, done_ = 0;
};

//! Run `worker` on `n` threads (this one included) and wait for all of them; returns n.
template <class F>
int run_on_threads(int n, F&& worker) {
  std::vector<std::thread> pool;
  for (int t = 1; t < n; ++t) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();
  return n;
}

}  // namespace sbmpo::app
