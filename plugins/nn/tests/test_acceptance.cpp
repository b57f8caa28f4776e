// The acceptance figures on the real OpenBottle data: next-action accuracy of the planner
// through the 8-d embedding on held-out human windows, against the majority class, the current
// action alone and multinomial logistic regressions (on an 8-d PCA of the standardised features
// and on all 159, each with the current action's one-hot); and the embodiment mapping's
// held-out residual against a constant predictor.
#include "autoencoder.h"
#include "baselines.h"
#include "embodiment.h"
#include "human_windows_loader.h"
#include "normalisation.h"
#include "planner.h"
#include "report.h"
#include "robot_csv.h"
#include "workflow.h"

#include <test_env.h>

#include <Eigen/SVD>
#include <gtest/gtest.h>

#include <algorithm>
#include <iostream>

namespace pipeline::nn {
namespace {

struct Scores {
  double network = 0, majority = 0, current = 0, pca_lr = 0, full_lr = 0;
};

// Multinomial logistic regression = the planner with no hidden layer, on other features.
double logistic_regression(const Eigen::MatrixXd& f, const HumanSamples& h, const Split& s, uint64_t seed) {
  PlannerOptions o;
  o.seed = seed;
  o.training.learning_rate = 1e-2;
  o.training.max_epochs = 1500;
  o.training.patience = 150;
  const auto part = [&](const std::vector<int64_t>& rows) {
    return PlannerSamples{select_rows(f, rows), select(h.current, rows), select(h.next, rows)};
  };
  const Planner p(train_planner(part(s.train), part(s.validation), o).network);
  const PlannerSamples test = part(s.test);
  return accuracy(test.next, p.predict(test.codes, test.current));
}

class NnAcceptance : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    at::set_num_threads(1);
    human_ = new HumanSamples(test_data::load_human_windows(pipe_test::openbottle_dir() / "human"));
  }
  static void TearDownTestSuite() { delete human_; }
  static HumanSamples* human_;
};
HumanSamples* NnAcceptance::human_ = nullptr;

TEST_F(NnAcceptance, NextActionAccuracyThroughTheEmbedding) {
  const HumanSamples& h = *human_;
  ASSERT_EQ(h.size(), 578u);
  Scores mean;
  const std::vector<uint64_t> seeds = {0, 1};
  for (uint64_t seed : seeds) {
    const Split s = split_indices(h.size(), 0.2, 0.2, seed);
    AutoencoderOptions ao;
    ao.seed = 100 + seed;
    ao.training.learning_rate = 3e-3;
    ao.training.max_epochs = 1500;
    ao.training.patience = 100;
    const AutoencoderResult ae = train_autoencoder(autoencoder_rows(h, s.train, true), autoencoder_rows(h, s.validation, true), ao);
    const Autoencoder encoder(ae.network);
    EXPECT_LT(encoder.standardised_error(select_rows(h.post, s.test)), 0.6) << "seed " << seed;

    PlannerOptions po;
    po.seed = 200 + seed;
    po.training.learning_rate = 3e-3;
    po.training.max_epochs = 3000;
    po.training.patience = 150;
    const PlannerSamples train = planner_samples(encoder, h, s.train);
    const Planner planner(train_planner(train, planner_samples(encoder, h, s.validation), po).network);
    const PlannerSamples test = planner_samples(encoder, h, s.test);
    Scores sc;
    sc.network = accuracy(test.next, planner.predict(test.codes, test.current));
    sc.majority = accuracy(test.next, majority_baseline(train.next, test.next.size()));
    sc.current = accuracy(test.next, current_action_baseline(train.current, train.next, test.current));

    const Normalisation norm = Normalisation::fit(select_rows(h.post, s.train));
    const Eigen::MatrixXd z = norm.apply(h.post);
    const Eigen::MatrixXd ztrain = select_rows(z, s.train);
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(ztrain.rowwise() - ztrain.colwise().mean(), Eigen::ComputeThinV);
    const Eigen::MatrixXd pca = z * svd.matrixV().leftCols(8);
    sc.pca_lr = logistic_regression(pca, h, s, 300 + seed);
    sc.full_lr = logistic_regression(z, h, s, 400 + seed);
    std::cout << "split " << seed << ": network " << sc.network << ", majority " << sc.majority << ", current action "
              << sc.current << ", LR on PCA-8 " << sc.pca_lr << ", LR on 159 " << sc.full_lr << "\n";
    mean.network += sc.network / seeds.size();
    mean.majority += sc.majority / seeds.size();
    mean.current += sc.current / seeds.size();
    mean.pca_lr += sc.pca_lr / seeds.size();
    mean.full_lr += sc.full_lr / seeds.size();

  }
  std::cout << "mean over splits: network " << mean.network << ", majority " << mean.majority << ", current action "
            << mean.current << ", LR on PCA-8 " << mean.pca_lr << ", LR on 159 " << mean.full_lr << "\n";
  EXPECT_NEAR(mean.majority, 0.2, 0.06);
  EXPECT_GT(mean.network, mean.current + 0.15);
  // Not clearly worse than a linear model on a linear 8-d embedding.
  EXPECT_GT(mean.network, mean.pca_lr - 0.06);
}

// Eq. 9 on held-out robot/human pairs of two splits. The residual is measured against each test
// robot sample's paired human embedding, exactly as before the mapping was trained on cell means,
// and compared with the best constant of either kind of training target; it must also beat the
// constant against the cell means, and mapped robot states must tell the planner more than the
// current action alone does.
TEST_F(NnAcceptance, EmbodimentResidualBelowAConstantPredictor) {
  const HumanSamples& h = *human_;
  const RobotSamples robot = read_robot_trials(pipe_test::openbottle_dir() / "robot", "success");
  for (uint64_t seed : {0, 1}) {
    const Split s = split_indices(h.size(), 0.2, 0.2, seed);
    AutoencoderOptions ao;
    ao.seed = 100 + seed;
    ao.training.learning_rate = 3e-3;
    ao.training.max_epochs = 1500;
    ao.training.patience = 100;
    const Autoencoder encoder(
        train_autoencoder(autoencoder_rows(h, s.train, true), autoencoder_rows(h, s.validation, true), ao).network);
    PlannerOptions po;
    po.seed = 200 + seed;
    po.training.learning_rate = 3e-3;
    po.training.max_epochs = 3000;
    po.training.patience = 150;
    const Planner planner(
        train_planner(planner_samples(encoder, h, s.train), planner_samples(encoder, h, s.validation), po).network);

    std::vector<int64_t> all(h.size());
    for (size_t i = 0; i < h.size(); ++i) all[i] = static_cast<int64_t>(i);
    const EmbodimentData d = embodiment_data(encoder, h, all, robot, 0.2, 0.2, seed);
    EXPECT_TRUE(d.pairing.unmatched.empty());
    EXPECT_GT(d.pairing.robot.size(), 260u);
    // No test pair's human partner contributes to a training target.
    for (int64_t p : d.split.test) {
      Eigen::RowVectorXd sum = Eigen::RowVectorXd::Zero(d.code.cols());
      int n = 0;
      for (size_t i = 0; i < h.size(); ++i) {
        const bool partner = std::any_of(d.split.test.begin(), d.split.test.end(),
                                         [&](int64_t q) { return d.pairing.human[static_cast<size_t>(q)] == static_cast<int64_t>(i); });
        if (!partner && h.current[i] == d.current[static_cast<size_t>(p)] && h.next[i] == d.next[static_cast<size_t>(p)]) {
          sum += encoder.encode(h.post.row(static_cast<Eigen::Index>(i))).row(0);
          ++n;
        }
      }
      ASSERT_GT(n, 0);
      EXPECT_LT((d.cell_mean.row(p) - sum / n).cwiseAbs().maxCoeff(), 1e-6);
    }

    // The stage's defaults: cell-mean targets, the original code's L2 penalty of 1e-3.
    EmbodimentOptions eo;
    eo.seed = 500 + seed;
    eo.training.learning_rate = 1e-3;
    eo.training.weight_decay = 1e-3;
    eo.training.batch_size = 32;
    eo.training.max_epochs = 3000;
    eo.training.patience = 200;
    const Embodiment mapping(train_embodiment(select_rows(d.robot, d.split.train), select_rows(d.cell_mean, d.split.train),
                                              select_rows(d.robot, d.split.validation),
                                              select_rows(d.cell_mean, d.split.validation), eo)
                                 .network);
    const Eigen::MatrixXd mapped = mapping.map(select_rows(d.robot, d.split.test));
    const auto residual_to = [&](const Eigen::MatrixXd& targets, const Eigen::RowVectorXd& prediction) {
      return (select_rows(targets, d.split.test).rowwise() - prediction).array().square().mean();
    };
    const Eigen::MatrixXd paired_test = select_rows(d.code, d.split.test), cell_test = select_rows(d.cell_mean, d.split.test);
    const double residual = (mapped - paired_test).array().square().mean();
    const double cell_residual = (mapped - cell_test).array().square().mean();
    const Eigen::RowVectorXd paired_constant = select_rows(d.code, d.split.train).colwise().mean();
    const Eigen::RowVectorXd cell_constant = select_rows(d.cell_mean, d.split.train).colwise().mean();
    const double constant = std::min(residual_to(d.code, paired_constant), residual_to(d.code, cell_constant));
    const double cell_constant_residual = residual_to(d.cell_mean, cell_constant);

    const std::vector<int> cur = select(d.current, d.split.test), nxt = select(d.next, d.split.test);
    const double chain = accuracy(nxt, planner.predict(mapped, cur));
    const double current_only = accuracy(nxt, current_action_baseline(select(h.current, s.train), select(h.next, s.train), cur));
    std::cout << "embodiment, split " << seed << ": held-out residual " << residual << " vs constant predictor "
              << constant << "; against cell means " << cell_residual << " vs " << cell_constant_residual
              << "; next-action accuracy of mapped robot states " << chain << ", current action alone " << current_only
              << " (" << nxt.size() << " pairs)\n";
    EXPECT_LT(residual, constant) << "split " << seed;
    EXPECT_LT(cell_residual, 0.75 * cell_constant_residual) << "split " << seed;
    EXPECT_GT(chain, current_only) << "split " << seed;

    // The stage's scores are these figures.
    const EmbodimentScores scores = embodiment_scores(mapped, d, d.split.test);
    EXPECT_NEAR(scores.residual, residual, 1e-12);
    EXPECT_NEAR(scores.cell_mean_residual, cell_residual, 1e-12);
    EXPECT_NEAR(scores.cell_mean_constant_residual, cell_constant_residual, 1e-12);
    EXPECT_NEAR(scores.constant_residual, residual_to(d.code, paired_constant), 1e-12);
  }
}

}  // namespace
}  // namespace pipeline::nn
