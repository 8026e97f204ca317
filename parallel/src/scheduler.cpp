#include "knudsen/parallel/scheduler.hpp"

#include <chrono>
#include <deque>
#include <stdexcept>
#include <string>
#include <thread>

namespace knudsen::parallel {

namespace {

// The scheduler's own tags, beside those of the helpers in world.cpp and the callers'.
constexpr int request_tag = (1 << 21) + 1;     // a free rank: "-1" or the task it finished
constexpr int assignment_tag = (1 << 21) + 2;  // rank 0: the task to run, or "-1": none left

// Rank 0's view: which tasks are finished, running, or ready.
class Board {
 public:
  Board(const std::vector<Task>& tasks, std::vector<bool> done)
      : tasks_(tasks), done_(std::move(done)), running_(tasks.size(), false) {
    done_.resize(tasks.size(), false);
    for (bool d : done_) left_ += d ? 0 : 1;
  }
  // The ready task of highest priority, or -1.
  long pick() const {
    long best = -1;
    for (std::size_t i = 0; i < tasks_.size(); ++i) {
      if (done_[i] || running_[i]) continue;
      bool ready = true;
      for (std::size_t j : tasks_[i].after) ready = ready && done_.at(j);
      if (!ready) continue;
      if (best < 0 || tasks_[i].priority > tasks_[static_cast<std::size_t>(best)].priority)
        best = static_cast<long>(i);
    }
    return best;
  }
  void start(std::size_t i) {
    running_[i] = true;
    ++running_count_;
  }
  void finish(std::size_t i) {
    running_[i] = false;
    --running_count_;
    done_[i] = true;
    --left_;
  }
  bool all_done() const { return left_ == 0; }
  bool stuck() const { return !all_done() && running_count_ == 0 && pick() < 0; }

 private:
  const std::vector<Task>& tasks_;
  std::vector<bool> done_;
  std::vector<bool> running_;
  std::size_t left_ = 0;
  std::size_t running_count_ = 0;
};

}  // namespace

void run_tasks(Communicator& comm, const std::vector<Task>& tasks, std::vector<bool> done,
               const TaskRunner& run, const std::function<void(std::size_t)>& on_finished) {
  const std::function<void()> nothing = [] {};
  if (comm.rank() != 0) {
    comm.send(0, request_tag, "-1");
    for (;;) {
      const long task = std::stol(receive(comm, assignment_tag).bytes);
      if (task < 0) return;
      run(static_cast<std::size_t>(task), nothing);
      comm.send(0, request_tag, std::to_string(task));
    }
  }

  Board board(tasks, std::move(done));
  std::deque<int> idle;  // ranks waiting for a task
  int stopped = 0;       // ranks told that none is left
  const auto serve = [&] {
    while (auto m = comm.poll(request_tag)) {
      const long finished = std::stol(m->bytes);
      if (finished >= 0) {
        board.finish(static_cast<std::size_t>(finished));
        if (on_finished) on_finished(static_cast<std::size_t>(finished));
      }
      idle.push_back(m->source);
    }
    while (!idle.empty()) {
      const long task = board.pick();
      if (task < 0) break;
      board.start(static_cast<std::size_t>(task));
      comm.send(idle.front(), assignment_tag, std::to_string(task));
      idle.pop_front();
    }
    if (board.all_done()) {
      for (; !idle.empty(); idle.pop_front(), ++stopped)
        comm.send(idle.front(), assignment_tag, "-1");
    }
  };
  const std::function<void()> serve_function = serve;

  auto pause = std::chrono::microseconds(50);
  for (;;) {
    serve();
    if (board.all_done() && stopped == comm.size() - 1) return;
    if (board.stuck() && static_cast<int>(idle.size()) == comm.size() - 1) {
      throw std::logic_error("run_tasks: some tasks wait for tasks that can never finish");
    }
    const long task = board.pick();
    if (task >= 0) {
      board.start(static_cast<std::size_t>(task));
      run(static_cast<std::size_t>(task), serve_function);
      board.finish(static_cast<std::size_t>(task));
      if (on_finished) on_finished(static_cast<std::size_t>(task));
      pause = std::chrono::microseconds(50);
      continue;
    }
    std::this_thread::sleep_for(pause);
    pause = std::min(pause * 2, std::chrono::microseconds(5000));
  }
}

}  // namespace knudsen::parallel
