#pragma once
// Dynamic scheduling of tasks over the ranks of a world: whenever a rank is free it takes the
// ready task of highest priority (longest expected first), so that tasks whose costs differ by
// orders of magnitude still keep every rank busy. Rank 0 hands the tasks out and runs tasks
// itself, serving the other ranks between its own task's steps; with one rank the tasks simply
// run in turn, in the same order.

#include <cstddef>
#include <functional>
#include <vector>

#include "knudsen/parallel/communicator.hpp"

namespace knudsen::parallel {

struct Task {
  double priority = 0.0;           // the higher, the sooner (e.g. the expected cost)
  std::vector<std::size_t> after;  // tasks that must be finished before this one may start
};

// Runs the task `task` on the calling rank; it must call `serve()` every so often (about every
// tenth of a second), which on rank 0 hands out tasks to the ranks that ask.
using TaskRunner = std::function<void(std::size_t task, const std::function<void()>& serve)>;

// Every rank calls it with the same `tasks` and `done`; the tasks not done run exactly once,
// each after those it waits for, and it returns on every rank once all are finished (or throws
// std::logic_error if some task can never start). `on_finished(task)` is called on rank 0 for
// each task finished, by any rank (for progress). Ties in priority go to the lower index.
void run_tasks(Communicator& comm, const std::vector<Task>& tasks, std::vector<bool> done,
               const TaskRunner& run,
               const std::function<void(std::size_t task)>& on_finished = {});

}  // namespace knudsen::parallel
