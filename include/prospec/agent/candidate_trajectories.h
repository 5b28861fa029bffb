// Imagined trajectories of the prospective planner as drawable polylines (no ROS, no torch): the
// probe head's decoded torso positions of each candidate, ranked by CQ, with the chosen one
// marked. The ROS layer turns them into one LINE_STRIP marker each.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

namespace prospec::agent {

using Point3 = std::array<double, 3>;

struct CandidateTrajectory {
  int index = 0;               // candidate index in the plan
  int rank = 0;                // 0 = highest CQ
  double cq = 0;               // cumulative discounted min-Q
  bool chosen = false;         // the executed candidate
  std::vector<Point3> points;  // t+1 world positions (z_0 .. z_t)
};

// points[i] holds candidate i's t+1 positions; cq has one value per candidate; `best` is the
// executed candidate. Throws std::invalid_argument on mismatched sizes or best out of range.
std::vector<CandidateTrajectory> rank_candidates(std::vector<std::vector<Point3>> points,
                                                 const std::vector<double>& cq, int best);

struct Rgba {
  float r = 0, g = 0, b = 0, a = 1;
};
// Colour of a rank among `count`: green (best) through yellow to red (worst).
Rgba rank_colour(int rank, int count);

// The Euclidean distance between two world positions (m).
double distance(const Point3& a, const Point3& b);

// What the probe decodes at a step where the probe body is at `now` and was at `before` one agent
// step earlier (nullptr: none, a segment's start): {vx, y, z}, vx the backward difference
// (now - before) / control_timestep along world x (0 without `before`), y and z as they are.
// Absolute x is not decodable from a camera that follows the body; integrate_probe_tracks
// turns decoded vx back into x.
Point3 probe_target(const Point3& now, const Point3* before, double control_timestep);

// Integrates the probe's per-step decoding into world positions: x advances by the decoded
// horizontal velocity times the control timestep from the true current torso position;
// y and z are the decoded torso offsets. decoded[i][j] = {vx, y, z} of candidate i, step j.
std::vector<std::vector<Point3>> integrate_probe_tracks(
    const std::vector<std::vector<Point3>>& decoded, const Point3& torso_now,
    double control_timestep);

}  // namespace prospec::agent
