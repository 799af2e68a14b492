#include "boomgov/compiler/pitch_table.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>

#include "boomgov/compiler/lyapunov_design.hpp"
#include "boomgov/runtime/closed_loop.hpp"
#include "boomgov/runtime/torque_constraints.hpp"
#include "boomgov/runtime/units.hpp"

namespace boomgov {
namespace {

template <int N>
Eigen::Matrix<double, N / 2, N / 2> diagonal_block(const Eigen::Matrix<double, N, N>& M, int b) {
  Eigen::Matrix<double, N / 2, N / 2> out;
  for (int i = 0; i < N / 2; ++i)
    for (int j = 0; j < N / 2; ++j) out(i, j) = M(2 * i + b, 2 * j + b);
  return out;
}

std::string degrees(double rad) {
  char text[32];
  std::snprintf(text, sizeof text, "%.2f", rad / kDeg);
  return text;
}

template <int N>
class TableDesigner {
 public:
  using Matrix = Eigen::Matrix<double, N, N>;
  using Block = Eigen::Matrix<double, N / 2, N / 2>;
  using BlockVector = Eigen::Matrix<double, N / 2, 1>;

  TableDesigner(const std::function<std::vector<Matrix>(double)>& loops_at, const std::vector<LyapunovShapeKey>& keys,
                const PitchTableSettings& settings)
      : loops_at_(loops_at), keys_(keys), settings_(settings) {}

  // The node at pitch p whose shapes are designed for the loops (one per true payload) at p and
  // at p -+ w (clamped to [lo, hi]; w = 0: at p alone, as LyapunovDesignerN at the design pitch),
  // certified within [lo, hi] for every loop; nullopt when a loop there is not stable or no common
  // shape exists (error_ set when that happened for one loop at w = 0, a hard failure).
  std::optional<LyapunovNode> node(double p, double w, double lo, double hi, std::optional<double> reach = std::nullopt) {
    std::vector<Matrix> also = loops_at_(p);
    const Matrix A = also.front();
    also.erase(also.begin());
    if (w > 0.0)
      for (const double end : {std::max(lo, p - w), std::min(hi, p + w)}) {
        if (end == p) continue;
        for (const Matrix& L : loops_at_(end)) also.push_back(L);
      }
    double rate = -largest_real_part(Eigen::MatrixXd(A));
    for (const Matrix& L : also) rate = std::min(rate, -largest_real_part(Eigen::MatrixXd(L)));
    if (!(rate > 0.0) || !(settings_.design_loop_rate > 0.0)) return std::nullopt;
    LyapunovNode n;
    n.pitch = p;
    n.decay_rate = settings_.design_decay_rate * rate / settings_.design_loop_rate;
    LyapunovDesignerN<N> designer(A, n.decay_rate, settings_.q_max, also);
    if (!designer.decoupled()) {
      error_ = "the closed loop near pitch " + degrees(p) + " deg does not decouple into the two blocks";
      return std::nullopt;
    }
    // Key by key: its shape, then its interval; the node's interval is their intersection.
    n.certified = {lo, hi};
    for (std::size_t k = 0; k < keys_.size(); ++k) {
      BlockVector direction = BlockVector::Zero();
      for (std::size_t i = 0; i < keys_[k].direction.size(); ++i) direction(static_cast<Eigen::Index>(i)) = keys_[k].direction[i];
      Block Q;
      std::string problem;
      if (!designer.block_shape(keys_[k].block, direction, Q, problem)) {
        if (also.empty()) error_ = "pitch " + degrees(p) + " deg: " + problem;
        return std::nullopt;
      }
      n.Q.push_back(Eigen::MatrixXd(Q));
      if (!narrow_to_certified(k, Q, p, n.certified, reach)) return std::nullopt;
    }
    return n;
  }

  // `seed` (a neighbouring load case's node) with its shapes kept and its interval recertified
  // on these loops within [lo, hi]; nullopt where a shape does not certify them at its pitch or
  // the interval misses `reach`. Checking costs eigenvalues where designing costs max-det solves.
  std::optional<LyapunovNode> reuse(const LyapunovNode& seed, double lo, double hi, std::optional<double> reach = std::nullopt) {
    if (seed.pitch < lo || seed.pitch > hi || seed.Q.size() != keys_.size()) return std::nullopt;
    LyapunovNode n = seed;
    n.certified = {lo, hi};
    for (std::size_t k = 0; k < keys_.size(); ++k)
      if (!narrow_to_certified(k, Block(seed.Q[k]), seed.pitch, n.certified, reach)) return std::nullopt;
    return n;
  }

  const std::string& error() const { return error_; }

 private:
  // Narrows `certified` to the applied pitches around p where key k's shape Q certifies every
  // loop (scanned outwards on the step, each end bisected to 1e-7 rad on the certified side);
  // false where it does not certify at p, or (given `reach`, a pitch the interval must contain:
  // the previous node's edge) as soon as the interval misses it.
  bool narrow_to_certified(std::size_t k, const Block& Q, double p, std::array<double, 2>& certified,
                           std::optional<double> reach) const {
    auto certifies = [&](double theta) {
      for (const Matrix& loop : loops_at_(theta)) {
        const Block a = diagonal_block<N>(loop, keys_[k].block);
        const Block L = a * Q + Q * a.transpose();
        if (!(Eigen::SelfAdjointEigenSolver<Block>(0.5 * (L + L.transpose()), Eigen::EigenvaluesOnly).eigenvalues().maxCoeff() < 0.0))
          return false;
      }
      return true;
    };
    if (!certifies(p)) return false;
    auto end = [&](double sign, double limit) {
      double inside = p;
      for (;;) {
        const double next = inside + sign * settings_.step;
        if (sign * (next - limit) >= 0.0) return certifies(limit) ? limit : bisect(inside, limit, certifies);
        if (!certifies(next)) return bisect(inside, next, certifies);
        inside = next;
      }
    };
    certified[0] = end(-1.0, certified[0]);
    if (reach && *reach < certified[0]) return false;
    certified[1] = end(1.0, certified[1]);
    return !(reach && *reach > certified[1]);
  }

  template <typename F>
  static double bisect(double inside, double outside, const F& certified) {
    while (std::abs(outside - inside) > 1e-7) {
      const double mid = 0.5 * (inside + outside);
      (certified(mid) ? inside : outside) = mid;
    }
    return inside;
  }

  const std::function<std::vector<Matrix>(double)>& loops_at_;
  const std::vector<LyapunovShapeKey>& keys_;
  PitchTableSettings settings_;
  std::string error_;
};

}  // namespace

std::vector<LyapunovShapeKey> shape_keys(const Artifact& artifact, int block_size) {
  LyapunovTable table;
  auto add = [&](const Eigen::VectorXd& beta) {
    for (int b = 0; b < 2; ++b) {
      std::vector<double> direction = shape_direction(block_part(beta, b, block_size));
      if (table.key_of(b, direction) < 0) table.keys.push_back({b, std::move(direction)});
    }
  };
  for (const LinearConstraint& c : artifact.constraints) add(c.beta);
  for (const LinearConstraint& c : artifact.edges) add(c.beta);
  // The torque rows' design normals (TorqueConstraintSet takes their P from the nodes).
  for (const TorqueConstraint& t : artifact.torque_constraints) add(design_torque_normal(artifact, t.input, t.sign));
  return table.keys;
}

template <int N>
bool design_pitch_node(const std::function<std::vector<Eigen::Matrix<double, N, N>>(double)>& loops_at,
                       const std::vector<LyapunovShapeKey>& keys, const std::array<double, 2>& cover,
                       const PitchTableSettings& settings, LyapunovTable& table, std::string& error) {
  table = LyapunovTable{};
  table.keys = keys;
  TableDesigner<N> designer(loops_at, keys, settings);
  std::optional<LyapunovNode> node = designer.node(settings.design_pitch, 0.0, std::min(cover[0], settings.design_pitch),
                                                   std::max(cover[1], settings.design_pitch));
  if (!node) {
    error = designer.error().empty() ? "no common Lyapunov shape certifies every true payload's loop at controller.design_pitch"
                                     : designer.error();
    return false;
  }
  node->serves = {std::min(cover[0], node->certified[0]), std::max(cover[1], node->certified[1])};
  table.nodes.push_back(*node);
  return true;
}

template <int N>
bool design_pitch_table(const std::function<std::vector<Eigen::Matrix<double, N, N>>(double)>& loops_at,
                        const std::vector<LyapunovShapeKey>& keys, const std::vector<std::array<double, 2>>& cover,
                        const PitchTableSettings& settings, LyapunovTable& table, std::string& error,
                        const LyapunovTable* neighbour) {
  table = LyapunovTable{};
  table.keys = keys;
  TableDesigner<N> designer(loops_at, keys, settings);
  std::vector<LyapunovNode> nodes;
  auto uncertified = [&](double lo, double hi, const std::string& why) {
    if (hi > lo) table.uncertified.push_back({{lo, hi}, why});
  };
  auto slow = [&](double lo, double hi) {
    const double mid = 0.5 * (lo + hi);
    char text[160];
    double rate = std::numeric_limits<double>::infinity();
    for (const auto& L : loops_at(mid)) rate = std::min(rate, -largest_real_part(Eigen::MatrixXd(L)));
    std::snprintf(text, sizeof text, "no node's Lyapunov matrices certify the loop here (it decays at %.3g 1/s at %.2f deg)", rate,
                  mid / kDeg);
    return std::string(text);
  };
  for (const auto& [lo, hi] : cover) {
    const double start = settings.design_pitch >= lo && settings.design_pitch <= hi ? settings.design_pitch : 0.5 * (lo + hi);
    std::optional<LyapunovNode> first = designer.node(start, 0.0, lo, hi);
    if (!first) {
      if (!designer.error().empty()) {
        error = designer.error();
        return false;
      }
      uncertified(lo, hi, slow(lo, hi));
      continue;
    }
    const std::size_t first_index = nodes.size();
    nodes.push_back(*first);
    // Outwards in both directions: the next node at p = edge +- w, designed for [p - w, p + w]
    // so that its interval reaches back to the edge; w starts at twice the last one's and is
    // halved (at most 10 times) until the node certifies beyond the edge and overlaps it.
    for (const double direction : {1.0, -1.0}) {
      LyapunovNode current = *first;
      double w = std::max(settings.step, 0.5 * (first->certified[1] - first->certified[0]));
      const double limit = direction > 0.0 ? hi : lo;
      // A node's end in the chain's direction: how far it certifies.
      auto far_end = [direction](const LyapunovNode& n) { return direction > 0.0 ? n.certified[1] : n.certified[0]; };
      for (;;) {
        const double edge = far_end(current);
        if (direction * (limit - edge) <= 1e-9) break;
        if (static_cast<int>(nodes.size()) >= settings.max_nodes) {
          uncertified(std::min(edge, limit), std::max(edge, limit), "the node budget (" + std::to_string(settings.max_nodes) + " nodes) is spent");
          break;
        }
        std::optional<LyapunovNode> next;
        // The neighbouring case's nodes first: those beyond the current one (the chain stays in
        // the order of pitch, which the serving intervals rely on) certified at the edge or placed
        // within twice the widest design interval beyond it; the one reaching farthest.
        if (neighbour)
          for (const LyapunovNode& seed : neighbour->nodes) {
            if (!(direction * (seed.pitch - current.pitch) > 0.0)) continue;
            const bool at_edge = seed.certified[0] <= edge && edge <= seed.certified[1];
            const double ahead = direction * (seed.pitch - edge);
            if (!at_edge && !(ahead > 0.0 && ahead <= 2.0 * settings.max_half_width)) continue;
            std::optional<LyapunovNode> n = designer.reuse(seed, lo, hi, edge);
            if (!n || !(direction * (far_end(*n) - edge) > 1e-9)) continue;
            if (!next || direction * (far_end(*n) - far_end(*next)) > 0.0) next = n;
          }
        w = std::min(2.0 * w, settings.max_half_width);
        for (int k = 0; k < 10 && !next; ++k, w *= 0.5) {  // (skipped when a neighbour's node serves)
          const double p = direction > 0.0 ? std::min(limit, edge + w) : std::max(limit, edge - w);
          std::optional<LyapunovNode> n = designer.node(p, w, lo, hi, edge);
          if (!n) continue;
          const bool overlaps = direction > 0.0 ? n->certified[0] <= edge : n->certified[1] >= edge;
          const bool beyond = direction * (far_end(*n) - edge) > 1e-9;
          if (overlaps && beyond) next = n;
        }
        if (!next) {
          // A hole: the next pitch (0.25 deg steps) whose node certifies itself.
          for (double p = edge + direction * 0.25 * kDeg; direction * (limit - p) >= 0.0 && !next; p += direction * 0.25 * kDeg)
            next = designer.node(p, 0.0, lo, hi);
          if (!designer.error().empty()) {
            error = designer.error();
            return false;
          }
          const double resume = next ? (direction > 0.0 ? next->certified[0] : next->certified[1]) : limit;
          uncertified(std::min(edge, resume), std::max(edge, resume), slow(std::min(edge, resume), std::max(edge, resume)));
          if (!next) break;
          w = settings.step;
        }
        nodes.push_back(*next);
        current = *next;
      }
    }
    std::sort(nodes.begin() + static_cast<std::ptrdiff_t>(first_index), nodes.end(),
              [](const LyapunovNode& a, const LyapunovNode& b) { return a.pitch < b.pitch; });
  }
  if (nodes.empty()) {
    error = "no pitch inside the loop's certified range has a certified Lyapunov matrix";
    return false;
  }
  // Serving boundaries: the middle of two neighbours' overlap (or of the hole between them).
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    nodes[i].serves[0] = i == 0 ? std::min(nodes[i].certified[0], cover.front()[0]) : nodes[i - 1].serves[1];
    if (i + 1 == nodes.size()) {
      nodes[i].serves[1] = std::max(nodes[i].certified[1], cover.back()[1]);
    } else {
      const double a = std::max(nodes[i].certified[0], nodes[i + 1].certified[0]);
      const double b = std::min(nodes[i].certified[1], nodes[i + 1].certified[1]);
      nodes[i].serves[1] = a <= b ? 0.5 * (a + b) : 0.5 * (nodes[i].certified[1] + nodes[i + 1].certified[0]);
    }
  }
  std::sort(table.uncertified.begin(), table.uncertified.end(),
            [](const UncertifiedPitch& a, const UncertifiedPitch& b) { return a.pitch[0] < b.pitch[0]; });
  table.nodes = std::move(nodes);
  return true;
}

template bool design_pitch_node<8>(const std::function<std::vector<Matrix8>(double)>&, const std::vector<LyapunovShapeKey>&,
                                   const std::array<double, 2>&, const PitchTableSettings&, LyapunovTable&, std::string&);
template bool design_pitch_node<10>(const std::function<std::vector<Matrix10>(double)>&, const std::vector<LyapunovShapeKey>&,
                                    const std::array<double, 2>&, const PitchTableSettings&, LyapunovTable&, std::string&);
template bool design_pitch_table<8>(const std::function<std::vector<Matrix8>(double)>&, const std::vector<LyapunovShapeKey>&,
                                    const std::vector<std::array<double, 2>>&, const PitchTableSettings&, LyapunovTable&, std::string&, const LyapunovTable*);
template bool design_pitch_table<10>(const std::function<std::vector<Matrix10>(double)>&, const std::vector<LyapunovShapeKey>&,
                                     const std::vector<std::array<double, 2>>&, const PitchTableSettings&, LyapunovTable&, std::string&, const LyapunovTable*);

}  // namespace boomgov
