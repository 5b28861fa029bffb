#include "prospec/agent/candidate_trajectories.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

namespace prospec::agent {

std::vector<CandidateTrajectory> rank_candidates(std::vector<std::vector<Point3>> points,
                                                 const std::vector<double>& cq, int best) {
  const int k = static_cast<int>(points.size());
  if (static_cast<int>(cq.size()) != k) {
    throw std::invalid_argument("rank_candidates: " + std::to_string(k) + " tracks but " +
                                std::to_string(cq.size()) + " CQ values");
  }
  if (best < 0 || best >= k) throw std::invalid_argument("rank_candidates: best out of range");
  for (const auto& track : points) {
    if (track.size() != points[0].size()) {
      throw std::invalid_argument("rank_candidates: tracks of different lengths");
    }
  }
  std::vector<int> order(k);
  std::iota(order.begin(), order.end(), 0);
  // Stable, so equal CQ keeps candidate order (deterministic colours).
  std::stable_sort(order.begin(), order.end(), [&cq](int a, int b) { return cq[a] > cq[b]; });
  std::vector<CandidateTrajectory> out(k);
  for (int r = 0; r < k; ++r) {
    const int i = order[r];
    out[i].index = i;
    out[i].rank = r;
    out[i].cq = cq[i];
    out[i].chosen = (i == best);
    out[i].points = std::move(points[i]);
  }
  return out;
}

Rgba rank_colour(int rank, int count) {
  const float f = count > 1 ? static_cast<float>(rank) / static_cast<float>(count - 1) : 0.f;
  // Green -> yellow -> red.
  Rgba c;
  c.r = std::min(1.f, 2.f * f);
  c.g = std::min(1.f, 2.f * (1.f - f));
  c.b = 0.1f;
  c.a = 0.9f;
  return c;
}

double distance(const Point3& a, const Point3& b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                   (a[2] - b[2]) * (a[2] - b[2]));
}

Point3 probe_target(const Point3& now, const Point3* before, double control_timestep) {
  const double vx = before ? (now[0] - (*before)[0]) / std::max(control_timestep, 1e-9) : 0.0;
  return {vx, now[1], now[2]};
}

std::vector<std::vector<Point3>> integrate_probe_tracks(
    const std::vector<std::vector<Point3>>& decoded, const Point3& torso_now,
    double control_timestep) {
  std::vector<std::vector<Point3>> tracks;
  tracks.reserve(decoded.size());
  for (const auto& steps : decoded) {
    std::vector<Point3> track;
    track.reserve(steps.size());
    double x = torso_now[0];
    for (size_t j = 0; j < steps.size(); ++j) {
      // Step 0 is the real latent: it starts at the true torso x. The velocity decoded at
      // step j is the backward difference (x_j - x_{j-1}) / dt, so it moves x from j-1 to j.
      if (j > 0) x += steps[j][0] * control_timestep;
      track.push_back({x, steps[j][1], steps[j][2]});
    }
    tracks.push_back(std::move(track));
  }
  return tracks;
}

}  // namespace prospec::agent
