// <pipe/parallel.h>: the same bits with any thread count, every block once, the first exception
// rethrown, nested and concurrent calls finishing, and a pool that stays and sleeps when idle.
#include <pipe/error.h>
#include <pipe/parallel.h>

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <ctime>
#include <filesystem>
#include <mutex>
#include <random>
#include <set>
#include <thread>
#include <vector>

#include <sys/wait.h>
#include <unistd.h>

using pipeline::BlockRange;
using pipeline::parallel_blocks;

namespace {

// A sum whose rounding depends on the order of the additions: per block, then in block order.
double blocked_sum(const std::vector<double>& x, unsigned threads) {
  const std::ptrdiff_t block = 97;
  std::vector<double> partial(pipeline::block_count(static_cast<std::ptrdiff_t>(x.size()), block));
  parallel_blocks(static_cast<std::ptrdiff_t>(x.size()), block, threads, [&](BlockRange r) {
    double s = 0;
    for (std::ptrdiff_t i = r.begin; i < r.end; ++i) s += x[static_cast<size_t>(i)];
    partial[r.index] = s;
  });
  double total = 0;
  for (double p : partial) total += p;
  return total;
}

std::vector<double> awkward_numbers(size_t n) {
  std::mt19937_64 rng(3);
  std::lognormal_distribution<double> d(0, 6);
  std::vector<double> x(n);
  for (double& v : x) v = d(rng) * (rng() % 2 ? 1 : -1);
  return x;
}

size_t threads_of_this_process() {
  size_t n = 0;
  for ([[maybe_unused]] const auto& task : std::filesystem::directory_iterator("/proc/self/task")) ++n;
  return n;
}

double process_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

}  // namespace

TEST(Parallel, SameBitsWithAnyThreadCountCallAfterCall) {
  const std::vector<double> x = awkward_numbers(100003);
  const double one = blocked_sum(x, 1);
  for (int call = 0; call < 50; ++call)
    for (unsigned threads : {2u, 3u, 8u, 64u}) ASSERT_EQ(blocked_sum(x, threads), one) << threads << " threads, call " << call;
}

TEST(Parallel, EveryBlockRunsOnceWithItsRange) {
  for (unsigned threads : {1u, 2u, 5u, 100u})
    for (std::ptrdiff_t items : {0, 1, 9, 10, 11, 1000}) {
      std::vector<std::atomic<int>> runs(pipeline::block_count(items, 10));
      std::atomic<std::ptrdiff_t> covered{0};
      parallel_blocks(items, 10, threads, [&](BlockRange r) {
        EXPECT_EQ(r.begin, static_cast<std::ptrdiff_t>(r.index) * 10);
        EXPECT_EQ(r.end, std::min(items, r.begin + 10));
        ++runs[r.index];
        covered += r.end - r.begin;
      });
      for (const auto& n : runs) EXPECT_EQ(n.load(), 1) << items << " items, " << threads << " threads";
      EXPECT_EQ(covered.load(), items);
    }
}

TEST(Parallel, TheFirstExceptionReachesTheCallerAndThePoolWorksAfterwards) {
  for (int attempt = 0; attempt < 20; ++attempt) {
    std::atomic<int> ran{0};
    try {
      parallel_blocks(1000, 1, 4, [&](BlockRange r) {
        ++ran;
        if (r.index == 7) throw pipeline::Error("block 7 failed");
      });
      FAIL() << "no exception";
    } catch (const pipeline::Error& e) {
      EXPECT_STREQ(e.what(), "block 7 failed");
    }
    EXPECT_LE(ran.load(), 1000);
  }
  const std::vector<double> x = awkward_numbers(5000);
  EXPECT_EQ(blocked_sum(x, 4), blocked_sum(x, 1));
}

TEST(Parallel, ABodyMayCallParallelBlocksAgain) {
  const std::vector<double> x = awkward_numbers(20000);
  const double expected = blocked_sum(x, 1);
  std::vector<double> inner(16);
  parallel_blocks(16, 1, 4, [&](BlockRange r) { inner[r.index] = blocked_sum(x, 4); });
  for (double v : inner) EXPECT_EQ(v, expected);
}

TEST(Parallel, CallersOnSeveralThreadsShareThePool) {
  const std::vector<double> x = awkward_numbers(30000);
  const double expected = blocked_sum(x, 1);
  std::vector<double> got(6);
  std::vector<std::thread> callers;
  for (size_t c = 0; c < got.size(); ++c)
    callers.emplace_back([&, c] {
      for (int call = 0; call < 30; ++call) got[c] = blocked_sum(x, 3);
    });
  for (auto& t : callers) t.join();
  for (double v : got) EXPECT_EQ(v, expected);
}

TEST(Parallel, WorkersStayBetweenCallsAndSleepWhenIdle) {
  const std::vector<double> x = awkward_numbers(10000);
  blocked_sum(x, 5);  // the pool now has at least 4 threads
  const size_t after_first = threads_of_this_process();
  EXPECT_GE(after_first, 5u);
  for (int call = 0; call < 100; ++call) blocked_sum(x, 5);
  EXPECT_EQ(threads_of_this_process(), after_first) << "calls reuse the pool's threads";
  // Idle workers wait on a condition variable: the process burns (almost) no CPU while asleep.
  const double before = process_cpu_seconds();
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_LT(process_cpu_seconds() - before, 0.05);
}

// An isolated stage runs in a child forked from a process whose pool is busy or idle: the child
// has none of its threads and gets a pool of its own, giving the same bits on several threads.
TEST(Parallel, AForkedChildGetsAPoolOfItsOwn) {
#ifdef __SANITIZE_ADDRESS__
  // GCC 12's AddressSanitizer keeps no fork handler for its allocator's locks: a lock the parent
  // held at the fork stays held in the child, and the threads the child starts block in calloc
  // (seen with gdb in the sanitizer build, 2 runs in 3). glibc's malloc, in every other build,
  // takes its locks across fork.
  GTEST_SKIP() << "the sanitizer's allocator is not fork-safe for threads started in the child";
#endif
  const std::vector<double> x = awkward_numbers(50000);
  const double expected = blocked_sum(x, 1);
  blocked_sum(x, 4);  // the parent's pool exists
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    ::alarm(20);  // a deadlock ends the child with SIGALRM instead of hanging the test
    std::mutex m;
    std::condition_variable second_thread;
    std::set<std::thread::id> ids;
    parallel_blocks(40, 1, 4, [&](BlockRange r) {
      std::unique_lock<std::mutex> lock(m);
      ids.insert(std::this_thread::get_id());
      if (ids.size() >= 2) second_thread.notify_all();
      // The first block waits for another thread to take a block, so the check does not depend
      // on how soon the scheduler runs the child's workers (a loaded machine, a sanitizer build);
      // the cap only ends the wait of a child that has no worker, which exits with 2 below.
      if (r.index == 0) second_thread.wait_for(lock, std::chrono::seconds(5), [&] { return ids.size() >= 2; });
    });
    ::_exit(blocked_sum(x, 4) != expected ? 1 : ids.size() < 2 ? 2 : 0);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status)) << "the child was killed by signal " << WTERMSIG(status);
  EXPECT_EQ(WEXITSTATUS(status), 0) << "1: other bits, 2: the child ran every block on one thread";
}
