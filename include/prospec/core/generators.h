// One explicit CPU random generator per role, each seeded from the run's seed, so that a run is
// reproducible and a checkpoint can restore every random stream exactly.
#pragma once

#include <ATen/CPUGeneratorImpl.h>
#include <torch/torch.h>

#include <cstdint>
#include <mutex>
#include <stdexcept>

namespace prospec::core {

enum class GeneratorRole : uint64_t {
  kReplay = 1,         // replay sampling indices
  kAugmentation = 2,   // crops and intensity
  kLearnerPolicy = 3,  // policy noise inside updates
  kActing = 4,         // policy noise when acting (and the planner)
  kExploration = 5,    // uniform actions of the initial random steps
  kCycleLoss = 6,      // random actions of the cycle-consistency loss's virtual trajectories
  kProbe = 7,          // the agent runtime's probe head (sampling of its training rows)
};

// splitmix64 of seed and role: distinct, well-mixed streams per role from one seed.
inline uint64_t role_seed(uint64_t seed, GeneratorRole role) {
  uint64_t z = seed * 0x9E3779B97F4A7C15ULL + static_cast<uint64_t>(role) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

inline at::Generator make_generator(uint64_t seed, GeneratorRole role) {
  return at::make_generator<at::CPUGeneratorImpl>(role_seed(seed, role));
}

inline torch::Tensor generator_state(const at::Generator& generator) {
  at::Generator handle = generator;  // shares the implementation
  std::lock_guard<std::mutex> lock(handle.mutex());
  return handle.get_state();
}

// Throws std::runtime_error (generator unchanged) when `state` is not a CPU generator state.
inline void set_generator_state(at::Generator& generator, const torch::Tensor& state) {
  const auto expected = generator_state(generator);
  if (state.scalar_type() != expected.scalar_type() || !state.sizes().equals(expected.sizes())) {
    throw std::runtime_error("checkpoint: a random generator state has the wrong size or type");
  }
  std::lock_guard<std::mutex> lock(generator.mutex());
  generator.set_state(state.contiguous());
}

}  // namespace prospec::core
