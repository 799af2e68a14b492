#pragma once
// The Lyapunov shapes over the applied pitch (docs/erg.md, "Lyapunov sets over the pitch range";
// the runtime side is boomgov/runtime/lyapunov_table.hpp). Nodes are placed outwards from the
// design pitch: each node's shapes are the max-det ones of the loop linearised at its pitch
// (LyapunovDesignerN), its interval the applied pitches over which every shape still certifies
// a decrease, and the next node goes as far out as keeps the intervals overlapping.

#include <array>
#include <functional>
#include <string>
#include <vector>

#include "boomgov/runtime/artifact.hpp"

namespace boomgov {

struct PitchTableSettings {
  double design_pitch = 0.0;       // the first node [rad]
  // alpha at a node = design_decay_rate x (its loops' slowest decay) / design_loop_rate, the nominal
  // loop's decay at the design pitch (the nominal design node's alpha is then the artifact's).
  double design_decay_rate = 0.0, design_loop_rate = 0.0;
  double q_max = 100.0;
  double step = 0.0008726646259971648;  // 0.05 deg: the certificate's scan, each end then bisected
  double max_half_width = 0.08726646259971647;  // 5 deg: a node's design interval is at most twice this
  int max_nodes = 400;
};

// The keys of every constraint's, edge's and torque row's blocks (block_size 4, or 5 with integral
// action; a torque row's of its design normal, design_torque_normal).
std::vector<LyapunovShapeKey> shape_keys(const Artifact& artifact, int block_size);

// `cover`: the applied pitches to certify (increasing, disjoint: a load case's certified
// intervals). `loops_at(theta3v)`: the closed loops linearised there (N x N, block-decoupled),
// one per true payload; a node certifies where every one of them decreases.
// False with a message when a node's max-det problem has no solution or the loop does not
// decouple; pitches the nodes cannot certify are listed in `uncertified`, with the reason.
// `neighbour`: a neighbouring load case's table (same keys), whose nodes are tried first, their
// shapes kept and their intervals recertified on these loops: neighbouring cases' loops differ
// little, and recertifying costs eigenvalues where designing a node costs max-det solves.
template <int N>
bool design_pitch_table(const std::function<std::vector<Eigen::Matrix<double, N, N>>(double)>& loops_at,
                        const std::vector<LyapunovShapeKey>& keys, const std::vector<std::array<double, 2>>& cover,
                        const PitchTableSettings& settings, LyapunovTable& table, std::string& error,
                        const LyapunovTable* neighbour = nullptr);

// The design_pitch scheme for one load case: one node at settings.design_pitch, its certified
// interval scanned within the hull `cover`, serving all of it.
template <int N>
bool design_pitch_node(const std::function<std::vector<Eigen::Matrix<double, N, N>>(double)>& loops_at,
                       const std::vector<LyapunovShapeKey>& keys, const std::array<double, 2>& cover,
                       const PitchTableSettings& settings, LyapunovTable& table, std::string& error);

}  // namespace boomgov
