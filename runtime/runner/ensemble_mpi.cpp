// The ranks of an ensemble under MPI (ensemble_ranks.hpp): rank 0 hands out chunks of
// member indices on request and receives rows. Every send is nonblocking (its buffer kept
// until MPI_Test says it is done), so neither side can block on the other: rank 0 sending a
// chunk while the rank it goes to sends rows. Errors return (MPI_ERRORS_RETURN) rather
// than abort, so that rank 0 can say which members a lost rank leaves missing.
#include <mpi.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <list>
#include <stdexcept>
#include <string>
#include <thread>

#include "ensemble_ranks.hpp"

namespace tfem::runner {

namespace {

enum message : int { request_members = 1, members_chunk = 2, finished_rows = 3, rank_done = 4 };

void check(int rc, const char* what) {
  if (rc == MPI_SUCCESS) return;
  char text[MPI_MAX_ERROR_STRING];
  int length = 0;
  MPI_Error_string(rc, text, &length);
  throw std::runtime_error(std::string("MPI: ") + what + " failed: " + std::string(text, std::size_t(length)) +
                           " (a rank was lost?)");
}

// Rows as bytes: per row its member, failed flag and the lengths of its two texts, then the
// texts. The ranks run the same binary on the same kind of machine, so integers go as they are.
void put(std::string& out, std::uint64_t x) { out.append(reinterpret_cast<const char*>(&x), sizeof x); }

std::uint64_t get(const std::string& in, std::size_t& at) {
  if (at + sizeof(std::uint64_t) > in.size()) throw std::runtime_error("MPI: a message of rows is cut short");
  std::uint64_t x;
  std::memcpy(&x, in.data() + at, sizeof x);
  at += sizeof x;
  return x;
}

std::string encode(const std::vector<member_row>& rows) {
  std::string out;
  for (const auto& r : rows) {
    put(out, r.member);
    put(out, r.failed ? 1 : 0);
    put(out, r.row.size());
    put(out, r.events.size());
    out += r.row;
    out += r.events;
  }
  return out;
}

void decode(const std::string& in, std::vector<member_row>& rows) {
  std::size_t at = 0;
  while (at < in.size()) {
    member_row r;
    r.member = std::size_t(get(in, at));
    r.failed = get(in, at) != 0;
    const std::size_t row_bytes = std::size_t(get(in, at)), events_bytes = std::size_t(get(in, at));
    if (at + row_bytes + events_bytes > in.size()) throw std::runtime_error("MPI: a message of rows is cut short");
    r.row = in.substr(at, row_bytes);
    r.events = in.substr(at + row_bytes, events_bytes);
    at += row_bytes + events_bytes;
    rows.push_back(std::move(r));
  }
}

class mpi_job final : public ensemble_ranks {
 public:
  mpi_job() {
    int initialised = 0;
    MPI_Initialized(&initialised);
    if (!initialised) {
      int provided = 0;
      // Only the main thread calls MPI; the member threads never do.
      if (MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided) != MPI_SUCCESS)
        throw std::runtime_error("MPI_Init_thread failed");
    }
    MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN);
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
    MPI_Comm node;
    MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, rank_, MPI_INFO_NULL, &node);
    MPI_Comm_size(node, &node_size_);
    MPI_Comm_free(&node);
  }
  ~mpi_job() override {
    for (auto& s : sends_) MPI_Wait(&s.request, MPI_STATUS_IGNORE);
    MPI_Finalize();
  }
  int rank() const override { return rank_; }
  int size() const override { return size_; }
  int size_on_this_node() const override { return node_size_; }

  bool all_ok(bool ok) override {
    int mine = ok ? 1 : 0, all = 0;
    check(MPI_Allreduce(&mine, &all, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD), "MPI_Allreduce");
    return all == 1;
  }

  bool serve(member_queue& queue, std::vector<member_row>& received) override {
    complete_sends();
    for (;;) {
      int arrived = 0;
      MPI_Status status;
      check(MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &arrived, &status), "MPI_Iprobe");
      if (!arrived) break;
      const std::string bytes = receive(status);
      const int from = status.MPI_SOURCE;
      if (status.MPI_TAG == request_members) {
        std::uint32_t threads = 1;
        if (bytes.size() == sizeof threads) std::memcpy(&threads, bytes.data(), sizeof threads);
        const std::vector<std::size_t> chunk = queue.take_chunk(chunk_size(queue.queued(), threads));
        std::string out;
        for (std::size_t m : chunk) put(out, m);
        send(std::move(out), from, members_chunk);
      } else if (status.MPI_TAG == finished_rows) {
        decode(bytes, received);
      } else if (status.MPI_TAG == rank_done) {
        ++done_ranks_;
      }
    }
    return done_ranks_ == size_ - 1;
  }

  bool work(member_queue& queue, std::size_t low, std::vector<member_row>& rows) override {
    complete_sends();
    if (!asked_ && !no_more_ && queue.queued() < low) {
      const std::uint32_t threads = std::uint32_t(low);
      send(std::string(reinterpret_cast<const char*>(&threads), sizeof threads), 0, request_members);
      asked_ = true;
    }
    if (asked_) {
      int arrived = 0;
      MPI_Status status;
      check(MPI_Iprobe(0, members_chunk, MPI_COMM_WORLD, &arrived, &status), "MPI_Iprobe");
      if (arrived) {
        const std::string bytes = receive(status);
        std::vector<std::size_t> chunk;
        for (std::size_t at = 0; at < bytes.size();) chunk.push_back(std::size_t(get(bytes, at)));
        asked_ = false;
        if (chunk.empty()) {
          no_more_ = true;
          queue.close();
        } else {
          queue.add(chunk);
        }
      }
    }
    if (!rows.empty()) {
      send(encode(rows), 0, finished_rows);
      rows.clear();
    }
    if (no_more_ && !done_sent_ && queue.drained()) {
      send(std::string(), 0, rank_done);
      done_sent_ = true;
    }
    return done_sent_ && sends_.empty();
  }

 private:
  struct pending_send {
    std::string bytes;
    MPI_Request request;
  };

  // Guided scheduling: a quarter of one rank's share of what is left, at least 1 member
  // and at most 64 per thread of the asking rank. Chunks
  // shrink to single members at the end, so a few expensive (chaotic) members cannot leave
  // the other ranks idle for long; early chunks are large, so that cheap members (well
  // under a millisecond) are not held up by a round trip to rank 0 per few members.
  std::size_t chunk_size(std::size_t left, std::uint32_t threads) const {
    const std::size_t t = std::max<std::uint32_t>(1, threads);
    return std::clamp<std::size_t>(left / (4 * std::size_t(size_)), 1, 64 * t);
  }

  std::string receive(const MPI_Status& status) {
    int count = 0;
    check(MPI_Get_count(&status, MPI_BYTE, &count), "MPI_Get_count");
    std::string bytes(std::size_t(count), '\0');
    check(MPI_Recv(bytes.data(), count, MPI_BYTE, status.MPI_SOURCE, status.MPI_TAG, MPI_COMM_WORLD,
                   MPI_STATUS_IGNORE),
          "MPI_Recv");
    return bytes;
  }

  void send(std::string bytes, int to, int tag) {
    sends_.push_back({std::move(bytes), MPI_REQUEST_NULL});
    pending_send& s = sends_.back();  // a std::list: the buffer stays where it is
    check(MPI_Isend(s.bytes.data(), int(s.bytes.size()), MPI_BYTE, to, tag, MPI_COMM_WORLD, &s.request), "MPI_Isend");
  }

  void complete_sends() {
    for (auto it = sends_.begin(); it != sends_.end();) {
      int done = 0;
      check(MPI_Test(&it->request, &done, MPI_STATUS_IGNORE), "MPI_Test");
      it = done ? sends_.erase(it) : std::next(it);
    }
  }

  int rank_ = 0, size_ = 1, node_size_ = 1;
  int done_ranks_ = 0;                       // rank 0: ranks that said they are done
  bool asked_ = false, no_more_ = false, done_sent_ = false;  // the other ranks
  std::list<pending_send> sends_;
};

}  // namespace

std::unique_ptr<ensemble_ranks> join_mpi_job() { return std::make_unique<mpi_job>(); }

}  // namespace tfem::runner
