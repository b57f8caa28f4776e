#include "autoencoder.h"
#include "human_windows_loader.h"
#include "planner.h"
#include "samples.h"

#include <test_env.h>

#include <gtest/gtest.h>

#include <chrono>
#include <iostream>

namespace pipe::nn {
namespace {

TEST(NnExplore, Accuracy) {
  at::set_num_threads(1);
  const HumanSamples h = testing::load_human_windows(pipe_test::openbottle_dir() / "human");
  ASSERT_EQ(h.size(), 578u);
  for (uint64_t seed : {1, 2, 3}) {
    const Split s = split_indices(h.size(), 0.2, 0.2, seed);
    const auto stack = [&](const std::vector<int64_t>& rows) {
      Eigen::MatrixXd m(2 * rows.size(), 159);
      m << select_rows(h.pre, rows), select_rows(h.post, rows);
      return m;
    };
    AutoencoderOptions ao;
    ao.seed = seed;
    ao.training.learning_rate = 3e-3;
    ao.training.patience = 100;
    auto t0 = std::chrono::steady_clock::now();
    auto ae = train_autoencoder(stack(s.train), stack(s.validation), ao);
    auto t1 = std::chrono::steady_clock::now();
    Autoencoder enc(ae.network);
    std::cout << "seed " << seed << " AE epochs " << ae.curve.train.size() << " best " << ae.curve.best_validation()
              << " test err " << enc.standardised_error(select_rows(h.post, s.test)) << " time "
              << std::chrono::duration<double>(t1 - t0).count() << "\n";
    PlannerOptions po;
    po.seed = seed;
    po.training.learning_rate = 3e-3;
    PlannerSamples tr{enc.encode(select_rows(h.post, s.train)), select(h.current, s.train), select(h.next, s.train)};
    PlannerSamples va{enc.encode(select_rows(h.post, s.validation)), select(h.current, s.validation),
                      select(h.next, s.validation)};
    auto pl = train_planner(tr, va, po);
    Planner planner(pl.network);
    auto pred = planner.predict(enc.encode(select_rows(h.post, s.test)), select(h.current, s.test));
    auto truth = select(h.next, s.test);
    int ok = 0;
    for (size_t i = 0; i < pred.size(); ++i) ok += pred[i] == truth[i];
    std::cout << "  planner epochs " << pl.curve.train.size() << " acc " << double(ok) / pred.size() << "\n";
    for (double w : {1.0, 0.1}) {
      auto t2 = std::chrono::steady_clock::now();
      auto joint = train_planner_jointly(ae.network, {select_rows(h.post, s.train), select(h.current, s.train), select(h.next, s.train)},
                                         {select_rows(h.post, s.validation), select(h.current, s.validation), select(h.next, s.validation)},
                                         po, w, 0.1);
      auto t3 = std::chrono::steady_clock::now();
      Autoencoder enc2(joint.autoencoder);
      Planner p2(joint.planner.network);
      auto pred2 = p2.predict(enc2.encode(select_rows(h.post, s.test)), select(h.current, s.test));
      int ok2 = 0;
      for (size_t i = 0; i < pred2.size(); ++i) ok2 += pred2[i] == truth[i];
      std::cout << "  joint w=" << w << " epochs " << joint.planner.curve.train.size() << " acc " << double(ok2) / pred2.size()
                << " recon " << enc2.standardised_error(select_rows(h.post, s.test)) << " time "
                << std::chrono::duration<double>(t3 - t2).count() << "\n";
    }
  }
}

}  // namespace
}  // namespace pipe::nn
