#pragma once
// StepProfile: wall time per named part of a training step (prospec_train --profile-steps N,
// the node's ~profile_steps), off by default. Header-only and torch-free so that the simulator,
// the core and the agent runtime time their own parts without a link dependency. libtorch's CPU
// operations are synchronous, so a scope's wall time is the time of the work inside it.
// Parts nest by name ("update/critic/target" lies inside "update/critic" inside "update").
#include <atomic>
#include <chrono>
#include <cstdio>
#include <map>
#include <mutex>
#include <string>

namespace prospec::core {

class StepProfile {
 public:
  struct Part {
    double seconds = 0;
    long long calls = 0;
  };

  // Turns timing on or off (all threads); off, a Scope costs one relaxed atomic load.
  static void enable(bool on) { state().on.store(on, std::memory_order_relaxed); }
  static bool enabled() { return state().on.load(std::memory_order_relaxed); }
  // The parts timed since the last take(), by name, and forgets them.
  static std::map<std::string, Part> take() {
    std::lock_guard<std::mutex> lock(state().mutex);
    std::map<std::string, Part> out;
    out.swap(state().parts);
    return out;
  }
  // One line per part: ms per step (over `steps` steps), % of part `whole`, calls per step; a
  // part's name is indented by its depth.
  static std::string table(const std::map<std::string, Part>& parts, long long steps,
                           const std::string& whole) {
    const auto it = parts.find(whole);
    const double total = it == parts.end() ? 0.0 : it->second.seconds;
    std::string out = "part                                             ms/step  % of " + whole +
                      "  calls/step\n";
    char line[256];
    std::map<std::string, int> depths;
    for (const auto& [name, part] : parts) {
      // Indented under the nearest part above it that was timed, named by the rest of the path.
      std::string parent = name;
      while (parent.find('/') != std::string::npos) {
        parent.erase(parent.rfind('/'));
        if (parts.count(parent)) break;
      }
      const bool nested = parent != name && parts.count(parent);
      const int depth = nested ? depths[parent] + 1 : 0;  // the parent sorts before its parts
      depths[name] = depth;
      const std::string label =
          std::string(2 * depth, ' ') + (nested ? name.substr(parent.size() + 1) : name);
      std::snprintf(line, sizeof line, "%-46s %9.2f %8.1f %11.2f\n", label.c_str(),
                    1e3 * part.seconds / static_cast<double>(steps),
                    total > 0 ? 100.0 * part.seconds / total : 0.0,
                    static_cast<double>(part.calls) / static_cast<double>(steps));
      out += line;
    }
    return out;
  }

  // Adds `seconds` to part `name` (one call).
  static void add(const char* name, double seconds) {
    std::lock_guard<std::mutex> lock(state().mutex);
    auto& part = state().parts[name];
    part.seconds += seconds;
    ++part.calls;
  }

  // Times consecutive parts of a block: next() ends the part under way and starts `name` (a
  // string literal: it is kept by pointer), finish() or the end of the block ends it.
  class Phases {
   public:
    Phases() = default;
    explicit Phases(const char* name) { next(name); }
    ~Phases() { finish(); }
    Phases(const Phases&) = delete;
    Phases& operator=(const Phases&) = delete;
    void next(const char* name) {
      finish();
      if (!enabled()) return;
      name_ = name;
      start_ = std::chrono::steady_clock::now();
    }
    void finish() {
      if (!name_) return;
      add(name_, std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count());
      name_ = nullptr;
    }

   private:
    const char* name_ = nullptr;
    std::chrono::steady_clock::time_point start_{};
  };
  // Times the enclosing block as part `name`.
  using Scope = Phases;

 private:
  struct State {
    std::atomic<bool> on{false};
    std::mutex mutex;
    std::map<std::string, Part> parts;
  };
  static State& state() {
    static State s;
    return s;
  }
};

}  // namespace prospec::core
