// The worker pool behind <pipe/parallel.h>.
#include <pipe/parallel.h>

#include <atomic>
#include <condition_variable>
#include <exception>
#include <list>
#include <mutex>
#include <thread>
#include <vector>

#include <unistd.h>

namespace pipeline {
inline namespace v0 {
namespace detail {
namespace {

// One parallel_blocks call. It lives on its caller's stack; the pool only reaches it while it
// is listed, and the caller unlists it and waits for the helpers that joined before returning.
struct Job {
  std::size_t blocks = 0;
  void (*call)(void*, std::size_t) = nullptr;
  void* context = nullptr;
  unsigned helpers_wanted = 0;  // pool threads that may still join (workers - 1 at the start)
  unsigned helpers_inside = 0;  // pool threads running its blocks now
  std::atomic<std::size_t> next{0};
  std::mutex failure_mutex;
  std::exception_ptr failure;

  // Takes blocks until none is left; the first exception stops everyone taking more.
  void work() {
    for (std::size_t b; (b = next.fetch_add(1)) < blocks;) {
      try {
        call(context, b);
      } catch (...) {
        std::lock_guard<std::mutex> lock(failure_mutex);
        if (!failure) failure = std::current_exception();
        next = blocks;
      }
    }
  }
};

// Set on a thread while it runs blocks: a nested call then runs inline, so a body that calls
// parallel_blocks can never wait for pool threads that are all waiting for it.
thread_local bool running_blocks = false;

class Pool {
 public:
  explicit Pool(pid_t owner) : owner_(owner) {}
  pid_t owner() const { return owner_; }

  void run(std::size_t blocks, unsigned workers, void (*call)(void*, std::size_t), void* context) {
    Job job;
    job.blocks = blocks;
    job.call = call;
    job.context = context;
    job.helpers_wanted = workers - 1;
    std::list<Job*>::iterator listed;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      // Grows to the largest helper count asked for. The threads are detached and live as long as
      // the process: idle, they hold nothing that exit would need.
      for (; started_ < job.helpers_wanted; ++started_) std::thread([this] { serve(); }).detach();
      listed = jobs_.insert(jobs_.end(), &job);
    }
    wake_.notify_all();
    running_blocks = true;
    job.work();
    running_blocks = false;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      jobs_.erase(listed);
      left_.wait(lock, [&] { return job.helpers_inside == 0; });
    }
    if (job.failure) std::rethrow_exception(job.failure);
  }

 private:
  void serve() {
    running_blocks = true;  // a pool thread only ever runs blocks
    std::unique_lock<std::mutex> lock(mutex_);
    for (;;) {
      Job* job = nullptr;
      wake_.wait(lock, [&] { return (job = open_job()) != nullptr; });
      --job->helpers_wanted;
      ++job->helpers_inside;
      lock.unlock();
      job->work();
      lock.lock();
      if (--job->helpers_inside == 0) left_.notify_all();
    }
  }

  // The oldest listed job that wants a helper and still has blocks to take.
  Job* open_job() const {
    for (Job* job : jobs_)
      if (job->helpers_wanted > 0 && job->next.load() < job->blocks) return job;
    return nullptr;
  }

  const pid_t owner_;
  std::mutex mutex_;
  std::condition_variable wake_, left_;
  std::list<Job*> jobs_;
  unsigned started_ = 0;
};

std::atomic<Pool*> current_pool{nullptr};

// The pool of this process. A child forked from a process with a pool (an isolated stage) did not
// inherit its threads, and its lock may have been held at the fork: the child makes its own. Pools
// are never freed; a forked copy's threads do not exist to be stopped.
Pool& pool() {
  const pid_t self = ::getpid();
  Pool* p = current_pool.load(std::memory_order_acquire);
  if (p && p->owner() == self) return *p;
  auto* fresh = new Pool(self);
  if (current_pool.compare_exchange_strong(p, fresh, std::memory_order_acq_rel)) return *fresh;
  delete fresh;  // another thread of this process installed one first; `p` is that one
  return *p;
}

}  // namespace

void run_blocks(std::size_t blocks, unsigned workers, void (*call)(void*, std::size_t), void* context) {
  if (running_blocks || workers <= 1) {
    for (std::size_t b = 0; b < blocks; ++b) call(context, b);
    return;
  }
  pool().run(blocks, workers, call, context);
}

}  // namespace detail
}  // namespace v0
}  // namespace pipeline
