// ProSpecObjective (prediction + cycle losses) and ProSpecConfig: which parameters each loss
// trains, masking, the ramp-up, serialization, config parsing and validation.

#include <gtest/gtest.h>
#include <torch/torch.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <tuple>
#include <vector>

#include "prospec/core/flow_dynamics.h"
#include "prospec/core/generators.h"
#include "prospec/core/networks.h"
#include "prospec/core/prospec_factory.h"
#include "prospec/core/prospec_objective.h"

namespace prospec::core {
namespace {

constexpr int64_t kLatent = 50;
constexpr int64_t kAction = 6;
constexpr uint64_t kSeed = 1;  // the run seed the objective derives its random stream from
constexpr int64_t kState = 12;
constexpr int64_t kBatch = 16;
constexpr int64_t kSteps = 5;

NetworkConfig small_networks() {
  NetworkConfig config;
  config.hidden_dim = 32;
  config.state_hidden_dim = 32;
  return config;
}

ObservationShape state_shape() {
  ObservationShape shape;
  shape.pixels = false;
  shape.state_dim = kState;
  return shape;
}

ProSpecConfig small_config() {
  ProSpecConfig config;
  config.projection_hidden = 64;
  config.projection_dim = 32;
  config.dynamics_hidden = 32;
  config.cycle_batch = 8;
  config.virtual_trajectories = 3;
  config.cycle_rampup_end_env_steps = 0;  // full weight from the first update
  return config;
}

SequenceBatch random_batch() {
  SequenceBatch batch;
  batch.first_obs = torch::randn({kBatch, kState});
  batch.future_obs = torch::randn({kBatch, kSteps + 1, kState});
  batch.actions = torch::rand({kBatch, kSteps + 1, kAction}) * 2 - 1;
  batch.rewards = torch::zeros({kBatch, kSteps + 1});
  batch.valid = torch::ones({kBatch, kSteps + 1});
  return batch;
}

// Everything a learner has around the objective: online/target encoder, actor, critic.
struct Fixture {
  Encoder encoder{small_networks(), state_shape()};
  Encoder target_encoder{small_networks(), state_shape()};
  Actor actor{kLatent, kAction, small_networks()};
  Critic critic{kLatent, kAction, small_networks()};
  std::shared_ptr<LatentDynamics> dynamics;
  std::unique_ptr<AuxiliaryObjective> objective;
  torch::Tensor obs = torch::randn({kBatch, kState});

  explicit Fixture(const ProSpecConfig& config) {
    copy_parameters(*encoder, *target_encoder);
    dynamics = make_latent_dynamics(config, kLatent, kAction);
    objective = make_prospec_objective(config, dynamics, kLatent, kAction, kSeed);
  }
  ProSpecObjective& prospec() { return dynamic_cast<ProSpecObjective&>(*objective); }
};

bool has_gradient(torch::nn::Module& module) {
  bool any = false;
  for (const auto& p : module.parameters()) {
    if (p.grad().defined() && p.grad().abs().sum().item<double>() > 0) any = true;
  }
  return any;
}

bool all_parameters_have_gradient(torch::nn::Module& module) {
  for (const auto& p : module.parameters()) {
    if (!p.grad().defined() || p.grad().abs().sum().item<double>() == 0) return false;
  }
  return true;
}

// The flow's coupling nets start with a zero output layer (identity coupling), so their first
// layers get a zero gradient on the very first update: W's V, the bias and the output layers
// are what must receive one.
bool flow_has_gradient(torch::nn::Module& flow) {
  auto params = flow.named_parameters();
  for (const char* name : {"v", "bias", "action_coupling.2.weight", "latent_coupling.2.weight"}) {
    const auto grad = params[name].grad();
    if (!grad.defined() || grad.abs().sum().item<double>() == 0) return false;
  }
  return true;
}

std::map<std::string, double> backward_once(Fixture& f, const SequenceBatch& batch) {
  std::map<std::string, double> stats;
  auto with_o0 = batch;
  with_o0.first_obs = f.obs;  // o_0 is what the encoder encoded
  f.objective->loss(f.encoder->forward(f.obs), with_o0, *f.target_encoder, 1000, stats).backward();
  return stats;
}

TEST(ProSpecObjectiveTest, FullLossTrainsEncoderDynamicsAndHeadsOnly) {
  torch::manual_seed(1);
  Fixture f(small_config());
  auto stats = backward_once(f, random_batch());
  EXPECT_TRUE(all_parameters_have_gradient(*f.encoder));
  EXPECT_TRUE(flow_has_gradient(*f.dynamics));
  // g and q train; g_m (the EMA target) and the target encoder do not; SAC nets untouched.
  for (auto& p : f.prospec().heads().trainable_parameters()) {
    ASSERT_TRUE(p.grad().defined());
    EXPECT_GT(p.grad().abs().sum().item<double>(), 0);
  }
  for (const auto& p : f.prospec().heads().named_parameters()) {
    if (p.key().rfind("target_projection", 0) == 0) {
      EXPECT_FALSE(p.value().grad().defined()) << p.key();
    }
  }
  EXPECT_FALSE(has_gradient(*f.target_encoder));
  EXPECT_FALSE(has_gradient(*f.actor));
  EXPECT_FALSE(has_gradient(*f.critic));
  EXPECT_GT(stats.at("prospec/pred_loss"), 0);
  EXPECT_GT(stats.at("prospec/cycle_loss"), 0);
  EXPECT_NEAR(stats.at("prospec/aux_loss"),
              stats.at("prospec/pred_loss") + stats.at("prospec/cycle_loss"), 1e-4);
}

// loss() runs both losses' forward rollouts as one batch; it must give what the two losses
// computed apart give, value and gradients, whichever of U and t is longer (the shorter side's
// actions are padded) and with fewer prediction rows than SAC rows.
TEST(ProSpecObjectiveTest, JointRolloutGivesTheLossesAndGradientsOfThePartsApart) {
  for (auto [u, t, prediction_batch] : {std::tuple{5, 6, 0}, {5, 3, 10}, {4, 4, 0}}) {
    SCOPED_TRACE("U " + std::to_string(u) + ", t " + std::to_string(t));
    auto config = small_config();
    config.prediction_steps = u;
    config.cycle_horizon = t;
    config.prediction_batch = prediction_batch;
    config.lambda_pred = 0.7;
    config.lambda_c = 1.3;
    torch::manual_seed(3);
    Fixture f(config);
    {
      // Off the identity start (zero output layers), so that every path carries a gradient.
      torch::NoGradGuard no_grad;
      for (auto& p : f.prospec().dynamics().parameters()) p.add_(0.1 * torch::randn_like(p));
    }
    auto batch = random_batch();
    batch.first_obs = f.obs;
    auto params = f.objective->parameters();
    for (auto& p : f.encoder->parameters()) params.push_back(p);
    auto generator = f.objective->random_generators().front();  // a handle on the stream
    const auto generator_before = generator_state(generator);
    auto run = [&](bool joint) {
      for (auto& p : params) p.mutable_grad() = torch::Tensor();
      set_generator_state(generator, generator_before);
      std::map<std::string, double> stats;
      const auto z = f.encoder->forward(f.obs);
      torch::Tensor loss;
      if (joint) {
        loss = f.objective->loss(z, batch, *f.target_encoder, 1000, stats);
      } else {
        loss =
            config.lambda_pred * f.prospec().prediction_loss(z, batch, *f.target_encoder, stats) +
            config.lambda_c * f.prospec().cycle_loss(z, batch, *f.target_encoder, stats);
      }
      loss.backward();
      std::vector<torch::Tensor> grads{loss.detach()};
      for (auto& p : params)
        grads.push_back(p.grad().defined() ? p.grad().clone() : torch::Tensor());
      return grads;
    };
    const auto apart = run(false);
    const auto joint = run(true);
    ASSERT_EQ(apart.size(), joint.size());
    EXPECT_GT(apart[0].item<double>(), 0.1);
    for (size_t i = 0; i < apart.size(); ++i) {
      ASSERT_TRUE(apart[i].defined()) << "tensor " << i;
      ASSERT_TRUE(joint[i].defined()) << "tensor " << i;
      EXPECT_GT(apart[i].abs().sum().item<double>(), 0) << "tensor " << i << " has no gradient";
      EXPECT_TRUE(torch::allclose(joint[i], apart[i], 1e-4, 1e-6))
          << "tensor " << i << ": max difference "
          << (joint[i] - apart[i]).abs().max().item<double>();
    }
  }
}

TEST(ProSpecObjectiveTest, LatentMseCycleLossAloneTrainsEncoderAndDynamicsNotHeads) {
  torch::manual_seed(2);
  auto config = small_config();
  config.cycle_distance = "latent_mse";
  config.prediction_loss = false;
  config.planner_enabled = false;  // a planner needs a prediction-trained model
  Fixture f(config);
  auto stats = backward_once(f, random_batch());
  EXPECT_EQ(stats.count("prospec/pred_loss"), 0u);
  EXPECT_TRUE(has_gradient(*f.encoder));
  EXPECT_TRUE(has_gradient(*f.dynamics));
  EXPECT_TRUE(flow_has_gradient(*f.dynamics));
  EXPECT_FALSE(has_gradient(f.prospec().heads()));
  EXPECT_FALSE(has_gradient(*f.target_encoder));
}

// The projected distance: the recovered start latent through q(g(.)) against g_m(f_m(o_0)).
// It trains the encoder, the dynamics and g, q; never the target encoder or g_m.
TEST(ProSpecObjectiveTest, ProjectedCycleLossTrainsOnlineSideOnly) {
  torch::manual_seed(21);
  auto config = small_config();
  config.cycle_distance = "projected";
  Fixture f(config);
  std::map<std::string, double> stats;
  auto batch = random_batch();
  batch.first_obs = f.obs;
  f.prospec().cycle_loss(f.encoder->forward(f.obs), batch, *f.target_encoder, stats).backward();
  EXPECT_TRUE(has_gradient(*f.encoder));
  EXPECT_TRUE(flow_has_gradient(*f.dynamics));
  for (auto& p : f.prospec().heads().trainable_parameters()) {
    ASSERT_TRUE(p.grad().defined());
    EXPECT_GT(p.grad().abs().sum().item<double>(), 0);
  }
  for (const auto& p : f.prospec().heads().named_parameters()) {
    if (p.key().rfind("target_projection", 0) == 0) {
      EXPECT_FALSE(p.value().grad().defined()) << p.key();
    }
  }
  EXPECT_FALSE(has_gradient(*f.target_encoder));
  EXPECT_FALSE(has_gradient(*f.actor));
  EXPECT_FALSE(has_gradient(*f.critic));
}

// With one step and an exact inverse the recovered start latent is W^T W z_0 whatever the
// random actions (docs/algorithm.md sec. 3), so the distance can be worked out here from the
// heads and W alone.
TEST(ProSpecObjectiveTest, ProjectedCycleDistanceIsOneMinusCosineOfTheRecoveredStart) {
  torch::manual_seed(22);
  auto config = small_config();
  config.cycle_distance = "projected";
  config.cycle_horizon = 1;
  config.cycle_action_weight = 0;
  Fixture f(config);
  torch::NoGradGuard no_grad;
  auto& flow = dynamic_cast<FlowDynamics&>(*f.dynamics);
  const auto w = flow.orthogonal_weight();  // [(D-d), D]
  const auto z0 = f.encoder->forward(f.obs);
  const int64_t n = std::min<int64_t>(config.cycle_batch, kBatch);
  const auto recovered = torch::matmul(z0.narrow(0, 0, n), torch::matmul(w.t(), w));
  const auto online = torch::nn::functional::normalize(
      f.prospec().heads().online(recovered), torch::nn::functional::NormalizeFuncOptions().dim(1));
  const auto target = torch::nn::functional::normalize(
      f.prospec().heads().target(f.target_encoder->forward(f.obs.narrow(0, 0, n))),
      torch::nn::functional::NormalizeFuncOptions().dim(1));
  const double expected = (1 - (online * target).sum(1)).mean().item<double>();
  std::map<std::string, double> stats;
  auto batch = random_batch();
  batch.first_obs = f.obs;
  const double got = f.prospec().cycle_loss(z0, batch, *f.target_encoder, stats).item<double>();
  EXPECT_NEAR(got, expected, 1e-5);
  EXPECT_GT(expected, 1e-3);  // not trivially zero
  // And it is not the latent distance: that one is the part of z_0 outside W's row space.
  EXPECT_GT(std::abs(stats.at("prospec/cycle_latent_mse") - got), 1e-4);
}

TEST(ProSpecObjectiveTest, PredictionLossAloneTrainsEncoderDynamicsAndHeads) {
  torch::manual_seed(3);
  auto config = small_config();
  config.cycle_loss = false;  // ProSpec-NC
  Fixture f(config);
  auto stats = backward_once(f, random_batch());
  EXPECT_EQ(stats.count("prospec/cycle_loss"), 0u);
  EXPECT_TRUE(all_parameters_have_gradient(*f.encoder));
  EXPECT_TRUE(flow_has_gradient(*f.dynamics));
  EXPECT_TRUE(has_gradient(f.prospec().heads()));
  EXPECT_FALSE(has_gradient(*f.target_encoder));
}

TEST(ProSpecObjectiveTest, MlpDynamicsCarriesThePredictionLoss) {
  torch::manual_seed(4);
  auto config = small_config();
  config.dynamics = "mlp";
  config.cycle_loss = false;  // ProSpec-MLP
  Fixture f(config);
  backward_once(f, random_batch());
  EXPECT_TRUE(all_parameters_have_gradient(*f.dynamics));
  EXPECT_TRUE(has_gradient(*f.encoder));
}

TEST(ProSpecObjectiveTest, InvalidStepsAreMaskedOut) {
  torch::manual_seed(5);
  auto config = small_config();
  config.cycle_loss = false;
  Fixture f(config);
  auto batch = random_batch();
  batch.valid.narrow(1, 2, kSteps - 1).zero_();  // only o_1, o_2 in o_0's episode
  std::map<std::string, double> stats;
  const auto z = f.encoder->forward(f.obs).detach();
  const double masked =
      f.prospec().prediction_loss(z, batch, *f.target_encoder, stats).item<double>();
  auto changed = batch;
  changed.future_obs = batch.future_obs.clone();
  changed.future_obs.narrow(1, 2, kSteps - 1).normal_();  // other data after the episode end
  const double after =
      f.prospec().prediction_loss(z, changed, *f.target_encoder, stats).item<double>();
  EXPECT_NEAR(masked, after, 1e-6);
  changed.future_obs.narrow(1, 0, 1).normal_();  // a valid step does count
  EXPECT_GT(
      std::abs(f.prospec().prediction_loss(z, changed, *f.target_encoder, stats).item<double>() -
               masked),
      1e-6);
  batch.valid.zero_();
  EXPECT_EQ(f.prospec().prediction_loss(z, batch, *f.target_encoder, stats).item<double>(), 0.0);
}

TEST(ProSpecObjectiveTest, PredictionLossIsOneMinusCosineSummedOverSteps) {
  torch::manual_seed(6);
  auto config = small_config();
  config.cycle_loss = false;
  Fixture f(config);
  std::map<std::string, double> stats;
  const auto z = f.encoder->forward(f.obs).detach();
  const double loss =
      f.prospec().prediction_loss(z, random_batch(), *f.target_encoder, stats).item<double>();
  EXPECT_GE(loss, 0.0);
  EXPECT_LE(loss, 2.0 * kSteps);
  EXPECT_NEAR(loss, kSteps * (1 - stats.at("prospec/pred_cosine")), 1e-4);
}

// Row by row, without the objective's batching: z_hat_u = h^u(z, a_0..a_{u-1}) and the target
// encoder's f_m(o_u), term(z_hat_u, f_m(o_u)) summed over u = 1..U, then the mean over rows.
template <typename Term>
// Step u's term weighted step_weight(u) (0 leaves the step out).
double mean_over_rows_of_summed_steps(
    Fixture& f, const torch::Tensor& z, const SequenceBatch& batch, Term term,
    const std::function<double(int64_t)>& step_weight = [](int64_t) { return 1.0; }) {
  torch::NoGradGuard no_grad;
  double total = 0;
  for (int64_t n = 0; n < kBatch; ++n) {
    auto latent = z.narrow(0, n, 1);
    for (int64_t u = 0; u < kSteps; ++u) {
      latent = f.dynamics->forward(latent, batch.actions.narrow(0, n, 1).select(1, u));
      total +=
          step_weight(u) *
          term(latent, f.target_encoder->forward(batch.future_obs.narrow(0, n, 1).select(1, u)));
    }
  }
  return total / kBatch;
}

// Eq. 4 recomputed here from the parts: z_hat_u = h^u(z, a_0..a_{u-1}), the prediction
// q(g(z_hat_u)) against the target g_m(f_m(o_u)), by torch's own cosine.
TEST(ProSpecObjectiveTest, PredictionLossEqualsTheCosineOfHeadsAndTargetsComputedApart) {
  torch::manual_seed(8);
  auto config = small_config();
  config.cycle_loss = false;
  Fixture f(config);
  const auto batch = random_batch();
  std::map<std::string, double> stats;
  const auto z = f.encoder->forward(f.obs).detach();
  const double loss =
      f.prospec().prediction_loss(z, batch, *f.target_encoder, stats).item<double>();
  const double expected = mean_over_rows_of_summed_steps(
      f, z, batch, [&f](const torch::Tensor& z_hat, const torch::Tensor& z_target) {
        const auto prediction = f.prospec().heads().online(z_hat);
        const auto target = f.prospec().heads().target(z_target);
        return 1 - torch::cosine_similarity(prediction, target, 1).item<double>();
      });
  EXPECT_GT(expected, 0.1);  // far from a perfect prediction, so the comparison means something
  EXPECT_NEAR(loss, expected, 1e-4);
}

// The latent-consistency term of `config` (weight w, decay rho, s steps) against the parts
// recomputed row by row: w x sum over u < s of rho^u mean_D (z_hat_u - f_m(o_u))^2, mean over
// the batch, added to eq. 4.
void expect_consistency_term(ProSpecConfig config, uint64_t seed) {
  torch::manual_seed(seed);
  config.cycle_loss = false;
  Fixture f(config);
  const auto batch = random_batch();
  std::map<std::string, double> stats;
  const auto z = f.encoder->forward(f.obs).detach();
  const double loss =
      f.prospec().prediction_loss(z, batch, *f.target_encoder, stats).item<double>();
  const int64_t s = config.latent_consistency_steps > 0 ? config.latent_consistency_steps : kSteps;
  const double expected = mean_over_rows_of_summed_steps(
      f, z, batch,
      [](const torch::Tensor& z_hat, const torch::Tensor& z_target) {
        return (z_hat - z_target).pow(2).mean().item<double>();
      },
      [&](int64_t u) {
        return u < s ? std::pow(config.latent_consistency_decay, static_cast<double>(u)) : 0.0;
      });
  EXPECT_GT(expected, 0.01);
  EXPECT_NEAR(stats.at("prospec/latent_consistency"), expected, 1e-4);
  EXPECT_NEAR(loss, stats.at("prospec/pred_loss") + config.latent_consistency_weight * expected,
              1e-4);
}

// latent_consistency_weight w adds the term to eq. 4; w = 0 leaves eq. 4 alone.
TEST(ProSpecObjectiveTest, LatentConsistencyAddsTheImaginedLatentsMseToEq4) {
  auto config = small_config();
  config.latent_consistency_weight = 0.5;
  expect_consistency_term(config, 9);

  config.cycle_loss = false;
  config.latent_consistency_weight = 0;
  Fixture plain(config);
  std::map<std::string, double> plain_stats;
  const double eq4 = plain.prospec()
                         .prediction_loss(plain.encoder->forward(plain.obs), random_batch(),
                                          *plain.target_encoder, plain_stats)
                         .item<double>();
  EXPECT_DOUBLE_EQ(eq4, plain_stats.at("prospec/pred_loss"));
  EXPECT_EQ(plain_stats.count("prospec/latent_consistency"), 0u);
}

// latent_consistency_decay rho and latent_consistency_steps s: step u's term weighted rho^u,
// only the first s steps.
TEST(ProSpecObjectiveTest, LatentConsistencyDecayAndStepsWeightTheSteps) {
  auto config = small_config();
  config.latent_consistency_weight = 2.0;
  config.latent_consistency_decay = 0.5;
  config.latent_consistency_steps = 3;
  expect_consistency_term(config, 19);
}

// Where the latent-consistency term's gradient goes: the difference it makes to each module's
// gradient (the same initial weights with and without the term). "encoder": the online encoder
// and the dynamics; "dynamics": the dynamics only. Never the heads or the target encoder.
TEST(ProSpecObjectiveTest, LatentConsistencyGradientReachesTheModulesItsModeNames) {
  const auto batch = random_batch();
  auto gradients = [&batch](const ProSpecConfig& config) {
    torch::manual_seed(23);
    Fixture f(config);
    {
      // Off the identity start (zero output layers), so that every path carries a gradient.
      torch::NoGradGuard no_grad;
      for (auto& p : f.prospec().dynamics().parameters()) p.add_(0.1 * torch::randn_like(p));
    }
    std::map<std::string, double> stats;
    f.prospec()
        .prediction_loss(f.encoder->forward(f.obs), batch, *f.target_encoder, stats)
        .backward();
    std::map<std::string, std::vector<torch::Tensor>> out;
    auto grads = [](torch::nn::Module& m) {
      std::vector<torch::Tensor> g;
      for (const auto& p : m.parameters()) {
        g.push_back(p.grad().defined() ? p.grad().clone() : torch::zeros_like(p));
      }
      return g;
    };
    out["encoder"] = grads(*f.encoder);
    out["dynamics"] = grads(*f.dynamics);
    out["heads"] = grads(f.prospec().heads());
    out["target_encoder"] = grads(*f.target_encoder);
    return out;
  };
  auto differs = [](const std::vector<torch::Tensor>& a, const std::vector<torch::Tensor>& b) {
    double most = 0;
    for (size_t i = 0; i < a.size(); ++i) {
      most = std::max(most, (a[i] - b[i]).abs().max().item<double>());
    }
    return most;
  };
  auto config = small_config();
  config.cycle_loss = false;
  const auto without = gradients(config);
  config.latent_consistency_weight = 1.0;
  for (const std::string mode : {"encoder", "dynamics"}) {
    SCOPED_TRACE(mode);
    config.latent_consistency_gradient = mode;
    const auto with = gradients(config);
    EXPECT_GT(differs(with.at("dynamics"), without.at("dynamics")), 1e-4);
    if (mode == "encoder") {
      EXPECT_GT(differs(with.at("encoder"), without.at("encoder")), 1e-4);
    } else {
      EXPECT_EQ(differs(with.at("encoder"), without.at("encoder")), 0.0);
    }
    EXPECT_EQ(differs(with.at("heads"), without.at("heads")), 0.0);
    EXPECT_EQ(differs(with.at("target_encoder"), without.at("target_encoder")), 0.0);
  }
}

TEST(ProSpecObjectiveTest, CycleLossCanBeDrivenDown) {
  torch::manual_seed(7);
  auto config = small_config();
  config.cycle_distance = "latent_mse";
  config.prediction_loss = false;
  config.planner_enabled = false;
  Fixture f(config);
  torch::optim::Adam adam(f.objective->parameters(), torch::optim::AdamOptions(3e-3));
  const auto z = torch::tanh(torch::randn({kBatch, kLatent}));
  std::map<std::string, double> stats;
  const auto batch = random_batch();
  auto cycle = [&] { return f.prospec().cycle_loss(z, batch, *f.target_encoder, stats); };
  const double start = cycle().item<double>();
  for (int step = 0; step < 150; ++step) {
    adam.zero_grad();
    cycle().backward();
    adam.step();
  }
  EXPECT_LT(cycle().item<double>(), 0.5 * start);
}

// Worked by hand: lambda_c exp(-5 (1 - i / 50000)^2) at i = 0, 25k, 50k env steps.
TEST(ProSpecObjectiveTest, GaussianRampUpOfLambdaC) {
  auto config = small_config();
  config.lambda_c = 2.0;
  config.cycle_rampup_end_env_steps = 50000;
  Fixture f(config);
  EXPECT_NEAR(f.prospec().cycle_weight(0), 2.0 * std::exp(-5.0), 1e-12);
  EXPECT_NEAR(f.prospec().cycle_weight(25000), 2.0 * std::exp(-1.25), 1e-12);
  EXPECT_DOUBLE_EQ(f.prospec().cycle_weight(50000), 2.0);
  EXPECT_DOUBLE_EQ(f.prospec().cycle_weight(1000000), 2.0);
}

TEST(ProSpecObjectiveTest, TargetProjectionFollowsByEma) {
  torch::manual_seed(8);
  auto config = small_config();
  config.projection_target_tau = 0.25;
  Fixture f(config);
  auto params = f.prospec().heads().named_parameters();
  {
    torch::NoGradGuard no_grad;
    params["projection.0.weight"].add_(1.0);
  }
  const auto before = params["target_projection.0.weight"].clone();
  f.objective->update_targets();
  const auto expected = 0.75 * before + 0.25 * params["projection.0.weight"];
  EXPECT_LT((params["target_projection.0.weight"] - expected).abs().max().item<double>(), 1e-6);
}

TEST(ProSpecObjectiveTest, SaveLoadRestoresWeightsAndCycleRandomness) {
  torch::manual_seed(9);
  Fixture a(small_config());
  torch::manual_seed(10);
  Fixture b(small_config());
  std::ostringstream bytes;
  {
    torch::serialize::OutputArchive archive;
    a.objective->save(archive);
    archive.save_to(bytes);
  }
  {
    std::istringstream in(bytes.str());
    torch::serialize::InputArchive archive;
    archive.load_from(in);
    b.objective->load(archive);
  }
  const auto z = torch::tanh(torch::randn({kBatch, kLatent}));
  const auto batch = random_batch();
  std::map<std::string, double> sa, sb;
  const auto la = a.objective->loss(z, batch, *a.target_encoder, 100, sa).item<double>();
  copy_parameters(*a.target_encoder, *b.target_encoder);
  const auto lb = b.objective->loss(z, batch, *b.target_encoder, 100, sb).item<double>();
  EXPECT_NEAR(la, lb, 1e-6);
  EXPECT_NEAR(sa.at("prospec/cycle_loss"), sb.at("prospec/cycle_loss"), 1e-7);
}

TEST(ProSpecObjectiveTest, RejectsBadBatchesAndDynamics) {
  torch::manual_seed(11);
  Fixture f(small_config());
  auto batch = random_batch();
  batch.actions = torch::zeros({kBatch, 2, kAction});  // fewer than U steps
  std::map<std::string, double> stats;
  const auto z = f.encoder->forward(f.obs);
  EXPECT_THROW(f.objective->loss(z, batch, *f.target_encoder, 0, stats), std::invalid_argument);
  EXPECT_THROW(f.objective->loss(z.narrow(1, 0, 10), random_batch(), *f.target_encoder, 0, stats),
               std::invalid_argument);
  auto config = small_config();
  EXPECT_THROW(ProSpecObjective(config, nullptr, kLatent, kAction, kSeed), std::invalid_argument);
  EXPECT_THROW(ProSpecObjective(config, f.dynamics, kLatent, 3, kSeed), std::invalid_argument);
  config.prediction_loss = false;
  config.cycle_loss = false;
  config.planner_enabled = false;
  EXPECT_EQ(make_prospec_objective(config, f.dynamics, kLatent, kAction, kSeed), nullptr);
}

}  // namespace
}  // namespace prospec::core
