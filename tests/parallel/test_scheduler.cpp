// The scheduler (parallel/scheduler.hpp) over a world of threads, one rank each: every task runs
// exactly once, never before the tasks it waits for, the free ranks take the highest priority
// first, and finished tasks are not run again. The communicator's helpers on the same world.

#include <doctest/doctest.h>

#include <atomic>
#include <deque>
#include <memory>
#include <mutex>
#include <thread>

#include "knudsen/parallel/communicator.hpp"
#include "knudsen/parallel/scheduler.hpp"

using namespace knudsen::parallel;

namespace {

// Ranks as threads of one process, with a mailbox each.
struct Mailboxes {
  std::mutex mutex;
  std::vector<std::deque<Message>> boxes;
};

class ThreadRank final : public Communicator {
 public:
  ThreadRank(std::shared_ptr<Mailboxes> boxes, int rank) : boxes_(std::move(boxes)), rank_(rank) {}
  int rank() const override { return rank_; }
  int size() const override { return static_cast<int>(boxes_->boxes.size()); }
  void send(int destination, int tag, std::string bytes) override {
    std::lock_guard lock(boxes_->mutex);
    boxes_->boxes.at(static_cast<std::size_t>(destination))
        .push_back({rank_, tag, std::move(bytes)});
  }
  std::optional<Message> poll(int tag) override {
    std::lock_guard lock(boxes_->mutex);
    auto& box = boxes_->boxes[static_cast<std::size_t>(rank_)];
    for (auto it = box.begin(); it != box.end(); ++it) {
      if (it->tag != tag) continue;
      Message m = std::move(*it);
      box.erase(it);
      return m;
    }
    return std::nullopt;
  }
  [[noreturn]] void abort(int status) override { throw std::runtime_error(std::to_string(status)); }
  std::string description() const override { return "threads"; }

 private:
  std::shared_ptr<Mailboxes> boxes_;
  int rank_;
};

// Runs `body(comm)` on `size` ranks, one thread each.
template <class Body>
void on_ranks(int size, Body body) {
  auto boxes = std::make_shared<Mailboxes>();
  boxes->boxes.resize(static_cast<std::size_t>(size));
  std::vector<std::thread> threads;
  for (int r = 0; r < size; ++r) {
    threads.emplace_back([&, r] {
      ThreadRank comm(boxes, r);
      body(comm);
    });
  }
  for (auto& t : threads) t.join();
}

}  // namespace

TEST_CASE("scheduler: one rank runs the ready tasks in turn, highest priority first") {
  // 0..3 are independent with priorities 1, 4, 2, 3; task 4 (priority 10) waits for 0 and 2
  const std::vector<Task> tasks{{1, {}}, {4, {}}, {2, {}}, {3, {}}, {10, {0, 2}}};
  std::vector<std::size_t> order, finished;
  on_ranks(1, [&](Communicator& comm) {
    run_tasks(
        comm, tasks, {}, [&](std::size_t t, const std::function<void()>&) { order.push_back(t); },
        [&](std::size_t t) { finished.push_back(t); });
  });
  CHECK(order == std::vector<std::size_t>{1, 3, 2, 0, 4});
  CHECK(finished == order);
  order.clear();
  on_ranks(1, [&](Communicator& comm) {  // finished before: not run again
    run_tasks(comm, tasks, {false, true, false, true, false},
              [&](std::size_t t, const std::function<void()>&) { order.push_back(t); });
  });
  CHECK(order == std::vector<std::size_t>{2, 0, 4});
}

TEST_CASE("scheduler: over 3 ranks every task runs once, after those it waits for") {
  // 40 tasks; every fifth waits for the four before it (as a study's analysis waits for its
  // replicas)
  std::vector<Task> tasks;
  for (std::size_t i = 0; i < 40; ++i) {
    Task t{static_cast<double>(i % 7), {}};
    if (i % 5 == 4) t.after = {i - 4, i - 3, i - 2, i - 1};
    tasks.push_back(t);
  }
  std::vector<std::atomic<int>> runs(tasks.size());
  std::vector<std::atomic<bool>> finished(tasks.size());
  std::atomic<int> early{0};
  std::vector<int> ran_on(tasks.size(), -1);
  std::mutex mutex;
  on_ranks(3, [&](Communicator& comm) {
    run_tasks(comm, tasks, {}, [&](std::size_t t, const std::function<void()>& serve) {
      for (std::size_t j : tasks[t].after) early += finished[j] ? 0 : 1;
      for (int k = 0; k < 3; ++k) {  // a task of a few steps, serving between them
        std::this_thread::sleep_for(std::chrono::microseconds(200));
        serve();
      }
      ++runs[t];
      finished[t] = true;
      std::lock_guard lock(mutex);
      ran_on[t] = comm.rank();
    });
  });
  for (std::size_t i = 0; i < tasks.size(); ++i) CHECK(runs[i] == 1);
  CHECK(early == 0);
  // every rank took part (40 tasks of 0.6 ms, dealt out as the ranks become free)
  for (int r = 0; r < 3; ++r) CHECK(std::count(ran_on.begin(), ran_on.end(), r) > 0);
}

TEST_CASE("communicator helpers: gather in rank order on rank 0, broadcast from rank 0") {
  std::vector<std::string> gathered;
  std::vector<std::string> received(4);
  on_ranks(4, [&](Communicator& comm) {
    const auto all = gather(comm, 7, "rank " + std::to_string(comm.rank()));
    if (comm.rank() == 0) gathered = all;
    received[static_cast<std::size_t>(comm.rank())] =
        broadcast(comm, 8, comm.rank() == 0 ? "from 0" : "ignored");
  });
  CHECK(gathered == std::vector<std::string>{"rank 0", "rank 1", "rank 2", "rank 3"});
  for (const auto& r : received) CHECK(r == "from 0");
}
