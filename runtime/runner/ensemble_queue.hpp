// The members a process has yet to run and the rows it has finished, between its threads
// (which take members and give back rows) and its main thread (which fills the queue, on MPI
// ranks from rank 0's chunks, and takes the rows to the journal or to rank 0). One mutex:
// members cost milliseconds to seconds each, so a lock per member is nothing.
#pragma once
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <mutex>
#include <vector>

#include "ensemble_rows.hpp"

namespace tfem::runner {

class member_queue {
 public:
  void add(const std::vector<std::size_t>& members) {
    std::lock_guard<std::mutex> lock(mutex_);
    queued_.insert(queued_.end(), members.begin(), members.end());
    work_.notify_all();
  }
  // No members will be added: threads that find the queue empty return.
  void close() {
    std::lock_guard<std::mutex> lock(mutex_);
    closed_ = true;
    work_.notify_all();
  }
  // A thread's next member; waits while the queue is empty but open. False: no more.
  bool take(std::size_t& member) {
    std::unique_lock<std::mutex> lock(mutex_);
    work_.wait(lock, [&] { return !queued_.empty() || closed_; });
    if (queued_.empty()) return false;
    member = queued_.front();
    queued_.pop_front();
    ++running_;
    return true;
  }
  // Up to n members for another rank, without waiting.
  std::vector<std::size_t> take_chunk(std::size_t n) {
    std::lock_guard<std::mutex> lock(mutex_);
    std::vector<std::size_t> chunk;
    while (chunk.size() < n && !queued_.empty()) {
      chunk.push_back(queued_.front());
      queued_.pop_front();
    }
    return chunk;
  }
  // A thread's finished member (taken with take()).
  void finish(member_row&& row) {
    std::lock_guard<std::mutex> lock(mutex_);
    finished_.push_back(std::move(row));
    --running_;
    rows_.notify_all();
  }
  // The main thread: waits up to `timeout` for finished rows, then moves them out.
  std::vector<member_row> finished_rows(std::chrono::milliseconds timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    rows_.wait_for(lock, timeout, [&] { return !finished_.empty(); });
    std::vector<member_row> out;
    out.swap(finished_);
    return out;
  }
  std::size_t queued() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return queued_.size();
  }
  // Closed, nothing queued or running, every finished row taken out.
  bool drained() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return closed_ && queued_.empty() && running_ == 0 && finished_.empty();
  }

 private:
  mutable std::mutex mutex_;
  std::condition_variable work_, rows_;
  std::deque<std::size_t> queued_;
  std::vector<member_row> finished_;
  std::size_t running_ = 0;
  bool closed_ = false;
};

}  // namespace tfem::runner
