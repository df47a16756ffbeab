// dist::Split (areabench/distribute.hpp) without MPI: two threads of this process play two ranks
// through an in-process all-gather, so the job split, the gather, the totals, the failure
// propagation and the divergence check are tested wherever MPI is not installed.
#include <gtest/gtest.h>

#include <condition_variable>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "areabench/distribute.hpp"
#include "areabench/errors.hpp"

namespace areabench::dist {
namespace {

// All-gather over the threads that call it: a reusable two-phase barrier.
class ThreadWorld : public Backend {
 public:
  explicit ThreadWorld(int n) : n_(n), blobs_(n) {}
  static thread_local int my_rank;
  int rank() const override { return my_rank; }
  int size() const override { return n_; }
  std::vector<std::string> allgather(const std::string& mine) override {
    std::unique_lock<std::mutex> lk(m_);
    const long long gen = gen_;
    blobs_[my_rank] = mine;
    if (++arrived_ == n_) {
      out_ = blobs_;
      arrived_ = 0;
      ++gen_;
      cv_.notify_all();
    } else {
      cv_.wait(lk, [&] { return gen_ != gen; });
    }
    return out_;
  }

 private:
  int n_;
  std::mutex m_;
  std::condition_variable cv_;
  int arrived_ = 0;
  long long gen_ = 0;
  std::vector<std::string> blobs_, out_;
};
thread_local int ThreadWorld::my_rank = 0;

// Runs body(rank) on `ranks` threads, each with the back end installed as its lockstep thread.
template <class F>
void on_ranks(int ranks, F body) {
  ThreadWorld world(ranks);
  std::vector<std::thread> th;
  for (int r = 0; r < ranks; ++r)
    th.emplace_back([&, r] {
      ThreadWorld::my_rank = r;
      install(&world);
      body(r);
      world.allgather("");  // no rank uninstalls while another still uses the back end
      install(nullptr);
    });
  for (auto& t : th) t.join();
}

// Job j's row: a value no rank could produce for another job.
double value_of(int job, int k) { return 1000.0 * job + k + 0.25; }

TEST(Distribute, InactiveWithoutBackEnd) {
  Split s("test", 5, 2);
  EXPECT_FALSE(s.active());
  EXPECT_EQ(s.local_jobs(), (std::vector<int>{0, 1, 2, 3, 4}));
  int calls = 0;
  s.run([&] { ++calls; }, [](int, double*) { FAIL(); }, [](int, const double*) { FAIL(); });
  EXPECT_EQ(calls, 1);
}

TEST(Distribute, TwoRanksSplitJobsAndGatherEveryRow) {
  std::vector<std::vector<double>> table(2);
  std::vector<std::vector<int>> local(2);
  std::vector<double> total(2);
  on_ranks(2, [&](int r) {
    const int jobs = 7, width = 3;
    std::vector<double> t(jobs * width, -1.0);
    Split s("test rows", jobs, width);
    EXPECT_TRUE(s.active());
    local[r] = s.local_jobs();
    double part = 0;
    s.add_total(&part);
    s.run(
        [&] {
          for (int j : s.local_jobs()) {
            for (int k = 0; k < width; ++k) t[j * width + k] = value_of(j, k);
            part += j;
          }
        },
        [&](int j, double* row) { std::copy_n(&t[j * width], width, row); },
        [&](int j, const double* row) {
          EXPECT_FALSE(s.mine(j));
          std::copy_n(row, width, &t[j * width]);
        });
    table[r] = t;
    total[r] = part;
  });
  EXPECT_EQ(local[0], (std::vector<int>{0, 2, 4, 6}));
  EXPECT_EQ(local[1], (std::vector<int>{1, 3, 5}));
  for (int r = 0; r < 2; ++r) {
    for (int j = 0; j < 7; ++j)
      for (int k = 0; k < 3; ++k) EXPECT_EQ(table[r][j * 3 + k], value_of(j, k)) << "rank " << r << " job " << j;
    EXPECT_EQ(total[r], 21.0);  // 0 + 1 + ... + 6 over both ranks
  }
}

TEST(Distribute, NestedLoopRunsLocally) {
  on_ranks(2, [&](int) {
    Split outer("outer", 4, 1);
    outer.run(
        [&] {
          Split inner("inner", 4, 1);
          EXPECT_FALSE(inner.active());
          EXPECT_EQ(inner.local_jobs().size(), 4u);
        },
        [](int, double* row) { row[0] = 1; }, [](int, const double*) {});
    EXPECT_TRUE(Split("after", 2, 1).active());  // the guard is released
  });
}

TEST(Distribute, FailureOnOneRankIsThrownOnEveryRankWithItsType) {
  std::vector<std::string> what(2);
  std::vector<int> input_error(2, 0);
  on_ranks(2, [&](int r) {
    Split s("test failure", 4, 1);
    try {
      s.run(
          [&] {
            if (r == 1) throw InputError("f.json", "svp.Lr_m", "expected a positive number");
          },
          [](int, double* row) { row[0] = 0; }, [](int, const double*) {});
    } catch (const InputError& e) {
      input_error[r] = 1;
      what[r] = e.what();
    }
    // Both ranks are still in step: the next loop works.
    Split next("next", 2, 1);
    double got = 0;
    next.run([] {}, [](int j, double* row) { row[0] = j + 10; }, [&](int, const double* row) { got = row[0]; });
    EXPECT_EQ(got, r == 0 ? 11.0 : 10.0);
  });
  EXPECT_EQ(input_error, (std::vector<int>{1, 1}));
  EXPECT_NE(what[0].find("svp.Lr_m"), std::string::npos) << what[0];
  EXPECT_NE(what[0].find("on MPI rank 1"), std::string::npos) << what[0];
  EXPECT_EQ(what[1].find("on MPI rank"), std::string::npos) << what[1];  // the original on its own rank
}

TEST(Distribute, DivergedRanksFailOnEveryRank) {
  std::vector<std::string> what(2);
  on_ranks(2, [&](int r) {
    try {
      Split s(r == 0 ? "yoyo truths" : "routing truths", 4, 1);
      s.run([] {}, [](int, double* row) { row[0] = 0; }, [](int, const double*) {});
    } catch (const std::logic_error& e) {
      what[r] = e.what();
    }
  });
  for (int r = 0; r < 2; ++r) EXPECT_NE(what[r].find("MPI ranks diverged"), std::string::npos) << r << ": " << what[r];
}

TEST(Distribute, LockstepClockIsRankZeroAtTheLastExchange) {
  std::vector<double> seen(2);
  on_ranks(2, [&](int r) {
    sync();
    seen[r] = lockstep_seconds();
  });
  EXPECT_EQ(seen[0], seen[1]);
  EXPECT_GT(seen[0], 0.0);
}

}  // namespace
}  // namespace areabench::dist
