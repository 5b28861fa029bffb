// Networks: shapes, gradients, initialisation, the tanh-Gaussian log-probability, parameter
// copies; and the image augmentation.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "prospec/core/augmentation.h"
#include "prospec/core/convolution_check.h"
#include "prospec/core/generators.h"
#include "prospec/core/networks.h"
#include "prospec/core/sac_learner.h"

namespace prospec::core {
namespace {

NetworkConfig small_network() {
  NetworkConfig n;
  n.num_filters = 8;
  n.hidden_dim = 32;
  return n;
}

ObservationShape pixel_shape() { return {true, 9, 84, 84, 0}; }

TEST(EncoderTest, PixelShapesRangeAndGradients) {
  Encoder encoder(small_network(), pixel_shape());
  auto obs = torch::randint(0, 256, {4, 9, 84, 84}, torch::kUInt8);
  auto z = encoder->forward(obs);
  ASSERT_EQ(z.sizes(), (std::vector<int64_t>{4, 50}));
  EXPECT_LE(z.abs().max().item<double>(), 1.0);  // tanh
  // uint8 and float 0..255 inputs mean the same thing.
  EXPECT_TRUE(torch::allclose(z, encoder->forward(obs.to(torch::kFloat32))));
  z.sum().backward();
  for (const auto& p : encoder->parameters()) {
    ASSERT_TRUE(p.grad().defined());
  }
  // The first conv is [F, 9, 3, 3] with stride 2: 84 -> 41 -> 39 -> 37 -> 35.
  EXPECT_EQ(encoder->named_parameters()["fc.weight"].size(1), 8 * 35 * 35);
}

// libtorch with its oneDNN kernels switched off, for a reference that does not share them.
class OneDnnOff {
 public:
  OneDnnOff() : was_(at::globalContext().userEnabledMkldnn()) {
    at::globalContext().setUserEnabledMkldnn(false);
  }
  ~OneDnnOff() { at::globalContext().setUserEnabledMkldnn(was_); }

 private:
  bool was_;
};

// Every path encoder_compute() chooses (fp32 or bf16, NCHW or channels-last asked for) computes
// the same encoder from the same fp32 weights as libtorch's reference kernels do, to bf16's
// rounding, in its latents and in every weight gradient, and those gradients are fp32. Debian
// 13's oneDNN gets NCHW convolutions with this test's 8 filters wrong: the chosen path must not.
TEST(EncoderTest, EveryChosenPathAgreesWithTheReferenceKernelsInLatentsAndGradients) {
  torch::manual_seed(7);  // one draw of weights and frames on every run
  Encoder reference(small_network(), pixel_shape());
  const auto obs = torch::randint(0, 256, {6, 9, 84, 84}, torch::kUInt8);
  torch::Tensor z_ref;
  {
    OneDnnOff off;
    z_ref = reference->forward(obs);
    z_ref.pow(2).sum().backward();
  }
  auto grads_ref = reference->named_parameters();
  for (const std::string precision : {"fp32", "bf16"}) {
    for (const bool channels_last : {false, true}) {
      Config config = parse_config("");
      config.network = small_network();
      config.system.encoder_precision = precision;
      config.system.encoder_channels_last = channels_last;
      std::string note;
      const auto compute = encoder_compute(config, pixel_shape(), &note);
      const std::string path = precision + (channels_last ? " channels-last" : " NCHW") + " (" +
                               (note.empty() ? "as asked" : note) + ")";
      Encoder encoder(small_network(), pixel_shape(), compute);
      copy_parameters(*reference, *encoder);
      const auto z = encoder->forward(obs);
      ASSERT_EQ(z.scalar_type(), torch::kFloat32);
      // fp32: float summation order only; bf16: 8 significant bits through 4 convs and an fc
      // (measured ~1e-2 of a latent in [-1, 1]).
      const bool bf16 = compute.dtype == torch::kBFloat16;
      EXPECT_LT((z - z_ref).abs().max().item<double>(), bf16 ? 0.08 : 1e-5) << path;
      z.pow(2).sum().backward();
      for (const auto& p : encoder->named_parameters()) {
        ASSERT_TRUE(p.value().grad().defined()) << p.key();
        EXPECT_EQ(p.value().scalar_type(), torch::kFloat32) << p.key();
        EXPECT_EQ(p.value().grad().scalar_type(), torch::kFloat32) << p.key();
        // bf16's own rounding (the fc over 9800 inputs, then LayerNorm's backward) leaves the
        // first convolutions' gradients at cosine 0.94-0.9999 of the reference over draws of
        // this small network (Debian 12 and 13); Debian 13's wrong NCHW paths gave zero
        // gradients or NaN (cosine 0).
        EXPECT_GT(lowest_cosine({p.value().grad()}, {grads_ref[p.key()].grad()}),
                  bf16 ? 0.9 : 1 - 1e-6)
            << p.key() << ", " << path;
      }
    }
  }
}

TEST(EncoderTest, Bf16IsUsedWhereTheCpuHasItAndOtherwiseFallsBackWithANote) {
  // A state encoder: this test is about the precision, not the convolutions' layout.
  const ObservationShape state{false, 0, 0, 0, 5};
  Config config = parse_config("");
  std::string note = "stale";
  EXPECT_EQ(encoder_compute(config, state, &note).dtype, torch::kFloat32);
  EXPECT_TRUE(note.empty());
  config.system.encoder_precision = "bf16";
  config.system.encoder_channels_last = true;
  const auto compute = encoder_compute(config, state, &note);
  EXPECT_TRUE(compute.channels_last);
  if (cpu_has_native_bf16()) {
    EXPECT_EQ(compute.dtype, torch::kBFloat16);
    EXPECT_TRUE(note.empty()) << note;
  } else {
    EXPECT_EQ(compute.dtype, torch::kFloat32);
    EXPECT_NE(note.find("no native bf16"), std::string::npos) << note;
    EXPECT_EQ(note.find('\n'), std::string::npos);
  }
  Config bad = parse_config("");
  EXPECT_THROW(apply_overrides(bad, {"system.encoder_precision=fp16"}), ConfigError);
}

TEST(EncoderTest, StateEncoderAndBadShapes) {
  ObservationShape state{false, 0, 0, 0, 5};
  Encoder encoder(small_network(), state);
  auto z = encoder->forward(torch::randn({3, 5}));
  EXPECT_EQ(z.sizes(), (std::vector<int64_t>{3, 50}));
  EXPECT_THROW(encoder->forward(torch::randn({3, 6})), std::invalid_argument);
  Encoder pixels(small_network(), pixel_shape());
  EXPECT_THROW(pixels->forward(torch::zeros({1, 9, 100, 100})), std::invalid_argument);
}

TEST(InitTest, DeltaOrthogonalConvAndOrthogonalLinear) {
  Encoder encoder(small_network(), pixel_shape());
  auto w = encoder->named_parameters()["body.0.weight"];  // [8, 9, 3, 3]
  auto centre = w.select(3, 1).select(2, 1);
  auto off_centre = w.detach().clone();
  off_centre.select(3, 1).select(2, 1).zero_();
  EXPECT_EQ(off_centre.abs().max().item<double>(), 0.0);  // every other tap exactly zero
  // 8 x 9: rows orthogonal with the ReLU gain sqrt(2).
  EXPECT_TRUE(torch::allclose(centre.mm(centre.t()), 2.0 * torch::eye(8), 1e-4, 1e-4));
  Critic critic(50, 6, small_network());
  auto l = critic->named_parameters()["q1.0.weight"];  // [32, 56]
  EXPECT_TRUE(torch::allclose(l.mm(l.t()), torch::eye(32), 1e-4, 1e-4));
}

TEST(ActorTest, ShapesBoundsAndDeterminism) {
  Actor actor(50, 6, small_network());
  auto z = torch::randn({7, 50});
  auto [mu, log_std] = actor->forward(z);
  EXPECT_EQ(mu.sizes(), (std::vector<int64_t>{7, 6}));
  EXPECT_GE(log_std.min().item<double>(), -10.0);
  EXPECT_LE(log_std.max().item<double>(), 2.0);
  auto g1 = make_generator(3, GeneratorRole::kActing);
  auto g2 = make_generator(3, GeneratorRole::kActing);
  auto s1 = actor->sample(z, g1);
  auto s2 = actor->sample(z, g2);
  EXPECT_TRUE(torch::equal(s1.action, s2.action));
  EXPECT_EQ(s1.log_prob.sizes(), (std::vector<int64_t>{7, 1}));
  EXPECT_LE(s1.action.abs().max().item<double>(), 1.0);  // tanh (saturates in float)
  EXPECT_TRUE(torch::allclose(actor->mean_action(z), torch::tanh(mu)));
}

double normal_cdf(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }

// The density of a = tanh(u), u ~ N(mu, std), measured numerically as the probability of a
// small interval around a (from the Gaussian CDF) over its width, against exp(log_prob).
TEST(ActorTest, TanhGaussianLogProbMatchesNumericalDensity) {
  torch::manual_seed(0);
  Actor actor(4, 1, small_network());
  auto gen = make_generator(11, GeneratorRole::kActing);
  auto z = torch::randn({64, 4});
  auto sample = actor->sample(z, gen);
  auto [mu, log_std] = actor->forward(z);
  int checked = 0;
  for (int64_t i = 0; i < 64; ++i) {
    const double a = sample.action[i][0].item<double>();
    if (std::abs(a) > 0.999) continue;  // the interval would leave (-1, 1)
    const double m = mu[i][0].item<double>(), s = std::exp(log_std[i][0].item<double>());
    const double h = 1e-4 * (1 - std::abs(a));
    const double p =
        normal_cdf((std::atanh(a + h) - m) / s) - normal_cdf((std::atanh(a - h) - m) / s);
    const double numerical = std::log(p / (2 * h));
    EXPECT_NEAR(sample.log_prob[i][0].item<double>(), numerical, 2e-3) << "sample " << i;
    ++checked;
  }
  EXPECT_GT(checked, 40);
}

TEST(ActorTest, ActorLossLeavesEncoderUntouched) {
  Encoder encoder(small_network(), pixel_shape());
  Actor actor(50, 6, small_network());
  Critic critic(50, 6, small_network());
  auto log_alpha = torch::zeros({1}, torch::requires_grad());
  auto gen = make_generator(1, GeneratorRole::kLearnerPolicy);
  auto z = encoder->forward(torch::randint(0, 256, {4, 9, 84, 84}, torch::kUInt8));
  auto losses = actor_and_alpha_losses(*actor, *critic, z, log_alpha, -6.0, gen);
  losses.actor.backward();
  for (const auto& p : encoder->parameters()) EXPECT_FALSE(p.grad().defined());
  for (const auto& p : actor->parameters()) EXPECT_TRUE(p.grad().defined());
  EXPECT_FALSE(log_alpha.grad().defined());  // alpha is detached in the actor loss
  losses.alpha.backward();
  EXPECT_TRUE(log_alpha.grad().defined());
}

TEST(CriticTest, TwinQShapesAndMin) {
  Critic critic(50, 6, small_network());
  auto z = torch::randn({5, 50}, torch::requires_grad());
  auto a = torch::rand({5, 6}) * 2 - 1;
  auto [q1, q2] = critic->forward(z, a);
  EXPECT_EQ(q1.sizes(), (std::vector<int64_t>{5, 1}));
  EXPECT_FALSE(torch::equal(q1, q2));  // independent heads
  EXPECT_TRUE(torch::equal(critic->min_q(z, a), torch::min(q1, q2)));
  critic->min_q(z, a).sum().backward();
  EXPECT_TRUE(z.grad().defined());
}

TEST(ParameterTest, CopyAndSoftUpdate) {
  Critic a(50, 6, small_network()), b(50, 6, small_network());
  copy_parameters(*a, *b);
  for (size_t i = 0; i < a->parameters().size(); ++i) {
    EXPECT_TRUE(torch::equal(a->parameters()[i], b->parameters()[i]));
  }
  Critic c(50, 6, small_network());
  auto before = c->parameters()[0].clone();
  soft_update(*a, *c, 0.25);
  EXPECT_TRUE(torch::allclose(c->parameters()[0], 0.25 * a->parameters()[0] + 0.75 * before));
  Critic other(50, 5, small_network());  // other action size
  auto untouched = other->parameters()[0].clone();
  EXPECT_THROW(copy_parameters(*a, *other), std::invalid_argument);
  EXPECT_TRUE(torch::equal(other->parameters()[0], untouched));
  EXPECT_THROW(soft_update(*a, *c, 1.5), std::invalid_argument);
}

AugmentationConfig crop_only() {
  AugmentationConfig c;
  c.intensity = false;
  return c;
}

TEST(AugmentationTest, CropOffsetsCoverZeroToSixteenInclusive) {
  Augmenter aug(crop_only(), 100, 84);
  // Pixel value = column index (and row index in channel 1): the crop's first value is its offset.
  auto cols = torch::arange(100, torch::kUInt8).view({1, 1, 1, 100}).expand({1, 1, 100, 100});
  auto rows = torch::arange(100, torch::kUInt8).view({1, 1, 100, 1}).expand({1, 1, 100, 100});
  auto frame = torch::cat({cols, rows, cols}, 1).expand({2000, 3, 100, 100}).contiguous();
  auto gen = make_generator(5, GeneratorRole::kAugmentation);
  auto out = aug.augment(frame, gen);
  ASSERT_EQ(out.sizes(), (std::vector<int64_t>{2000, 3, 84, 84}));
  auto left = out.select(1, 0).select(1, 0).select(1, 0);
  auto top = out.select(1, 1).select(1, 0).select(1, 0);
  EXPECT_EQ(left.min().item<int>(), 0);
  EXPECT_EQ(left.max().item<int>(), 16);
  EXPECT_EQ(top.min().item<int>(), 0);
  EXPECT_EQ(top.max().item<int>(), 16);
  // Each crop is a contiguous window: values rise by exactly 1 per column.
  auto diff = out.select(1, 0).narrow(2, 1, 83) - out.select(1, 0).narrow(2, 0, 83);
  EXPECT_TRUE(torch::all(diff == 1).item<bool>());
}

TEST(AugmentationTest, IntensityKeepsShapeAndBoundedRange) {
  AugmentationConfig config;  // crop + intensity, scale 0.05
  Augmenter aug(config, 100, 84);
  auto frames = torch::full({64, 2, 9, 100, 100}, 200, torch::kUInt8);  // [N, U, C, H, W]
  auto gen = make_generator(6, GeneratorRole::kAugmentation);
  auto out = aug.augment(frames, gen);
  ASSERT_EQ(out.sizes(), (std::vector<int64_t>{64, 2, 9, 84, 84}));
  EXPECT_EQ(out.scalar_type(), torch::kFloat32);
  // Factors lie in [1 - 2*0.05, 1 + 2*0.05] and are constant within each image.
  EXPECT_GE(out.min().item<double>(), 200 * 0.9 - 1e-3);
  EXPECT_LE(out.max().item<double>(), 200 * 1.1 + 1e-3);
  auto flat = out.view({128, -1});
  EXPECT_TRUE(torch::allclose(flat.amin(1), flat.amax(1)));
  EXPECT_GT(flat.amin(1).std().item<double>(), 1.0);  // but differ between images
}

// Shift on CPU bytes reads the window without a padded copy; it must give pad-then-crop's floats
// exactly, for the same draws (a seed's run unchanged), at every offset, edges included.
TEST(AugmentationTest, ShiftFromBytesIsPadThenCropExactly) {
  AugmentationConfig shift = crop_only();
  shift.mode = "shift";
  Augmenter aug(shift, 84, 84);
  auto frames = torch::randint(0, 256, {40, 2, 9, 84, 84}, torch::kUInt8);  // [N, U, C, H, W]
  auto gen = make_generator(11, GeneratorRole::kAugmentation);
  auto out = aug.augment(frames, gen).view({80, 9, 84, 84});
  auto again = make_generator(11, GeneratorRole::kAugmentation);
  const int64_t pad = shift.pad;
  auto top = torch::randint(0, 2 * pad + 1, {80}, again, torch::kInt64);
  auto left = torch::randint(0, 2 * pad + 1, {80}, again, torch::kInt64);
  namespace F = torch::nn::functional;
  auto padded = F::pad(frames.view({80, 9, 84, 84}).to(torch::kFloat32),
                       F::PadFuncOptions({pad, pad, pad, pad}).mode(torch::kReplicate));
  std::set<int64_t> offsets;
  for (int64_t n = 0; n < 80; ++n) {
    const int64_t t = top[n].item<int64_t>(), l = left[n].item<int64_t>();
    offsets.insert(t);
    offsets.insert(l);
    EXPECT_TRUE(torch::equal(out[n], padded[n].narrow(1, t, 84).narrow(2, l, 84)))
        << "image " << n << " at " << t << ", " << l;
  }
  EXPECT_TRUE(offsets.count(0) && offsets.count(2 * pad)) << "the draws missed an edge offset";
}

TEST(AugmentationTest, ShiftModeAndCentreView) {
  AugmentationConfig shift = crop_only();
  shift.mode = "shift";
  Augmenter aug(shift, 84, 84);
  auto frames = torch::randint(0, 256, {8, 9, 84, 84}, torch::kUInt8);
  auto gen = make_generator(7, GeneratorRole::kAugmentation);
  auto out = aug.augment(frames, gen);
  EXPECT_EQ(out.sizes(), frames.sizes());
  // Each image is one 84x84 window of the frame padded by `pad` with its edge pixels, at an
  // offset in 0..2*pad; over 8 images the offsets are not all the centre one.
  namespace F = torch::nn::functional;
  const int64_t pad = shift.pad;
  auto padded = F::pad(frames.to(torch::kFloat32),
                       F::PadFuncOptions({pad, pad, pad, pad}).mode(torch::kReplicate));
  int off_centre = 0;
  for (int64_t n = 0; n < frames.size(0); ++n) {
    int matches = 0;
    for (int64_t dy = 0; dy <= 2 * pad; ++dy) {
      for (int64_t dx = 0; dx <= 2 * pad; ++dx) {
        if (torch::equal(out[n], padded[n].narrow(1, dy, 84).narrow(2, dx, 84))) {
          ++matches;
          off_centre += dy != pad || dx != pad;
        }
      }
    }
    EXPECT_EQ(matches, 1) << "image " << n;
  }
  EXPECT_GT(off_centre, 0);
  EXPECT_THROW(Augmenter(shift, 100, 84), std::invalid_argument);
  Augmenter crop(crop_only(), 100, 84);
  auto big = torch::randint(0, 256, {2, 9, 100, 100}, torch::kUInt8);
  EXPECT_TRUE(
      torch::equal(crop.centre(big), big.narrow(2, 8, 84).narrow(3, 8, 84).to(torch::kFloat32)));
  EXPECT_THROW(crop.augment(torch::zeros({2, 9, 84, 84}), gen), std::invalid_argument);
}

}  // namespace
}  // namespace prospec::core
