#pragma once
// Lyapunov matrices over the applied pitch (docs/erg.md, "Lyapunov sets over the pitch range";
// issue 15 item 2). One P designed at one pitch certifies a decrease only a degree or two around
// it (docs/compiler.md s.6), so the compiler designs the block shapes of every P at a chain of
// pitch nodes, each certified over its own interval, and the runtime takes each constraint's P
// from the node serving the applied pitch theta3v.
//
// Every P of a decoupled loop is a block scaling of a few block shapes (docs/compiler.md s.5):
// Q = blockdiag(s1 Q1, s2 Q2) scaled to beta^T Q beta = 1, Q_b the max-det shape of block b for
// the unit direction of beta's part in it. A node therefore stores one Q per shape key (a block
// and a direction); a constraint's P at the node follows from its beta (`lyapunov_coefficients`).

#include <array>
#include <string>
#include <vector>

#include <Eigen/Dense>

namespace boomgov {

// How the margin's P depend on the applied pitch (docs/erg.md): one P per constraint designed at
// the design pitch (the paper's scheme), or node by node over the pitch range.
enum class LyapunovScheme { design_pitch, pitch_table };
const char* to_string(LyapunovScheme scheme);

// Block b of the loop's state holds the states 2 i + b: (theta1, theta3, dtheta1, dtheta3 [, xi3])
// and (theta2, theta4, dtheta2, dtheta4 [, xi4]).
struct LyapunovShapeKey {
  int block = 0;
  std::vector<double> direction;  // unit, first non-zero entry positive; empty: no direction (q_max)
};

struct LyapunovNode {
  double pitch = 0.0;                      // where its shapes were designed [rad]
  double decay_rate = 0.0;                 // their alpha [1/s]
  std::array<double, 2> certified = {0.0, 0.0};  // applied pitch where every shape certifies decrease
  std::array<double, 2> serves = {0.0, 0.0};     // where the runtime uses it: adjoining, increasing
  std::vector<Eigen::MatrixXd> Q;          // per key, the block's Q (4 x 4, with integral action 5 x 5)
};

struct UncertifiedPitch {
  std::array<double, 2> pitch = {0.0, 0.0};  // [rad]
  std::string reason;
};

struct LyapunovTable {
  std::vector<LyapunovShapeKey> keys;
  std::vector<LyapunovNode> nodes;           // by increasing pitch; empty: one P per constraint
  std::vector<UncertifiedPitch> uncertified;  // pitches inside the loop's certified range no node certifies
  bool empty() const noexcept { return nodes.empty(); }
  // The key of block b with this direction (shape_direction's), -1 if none.
  int key_of(int block, const std::vector<double>& direction) const noexcept;
  // The node serving applied pitch theta3v (the first or last one beyond the ends).
  int node_of(double theta3v) const noexcept;
};

// The block scalings s of Q = blockdiag(s1 Q1, s2 Q2) maximising log det Q subject to
// s1 a1 + s2 a2 <= |beta|^2 and s_b <= 1 (docs/compiler.md s.5), a_b = beta_b^T Q_b beta_b
// (0 where beta has no part in block b).
void block_scalings(const double a[2], double beta_norm2, double s[2]) noexcept;

// V = c_1 e_1^T Q_1^-1 e_1 + c_2 e_2^T Q_2^-1 e_2 for the P normalised to beta^T P^-1 beta = 1:
// c_b = (s1 a1 + s2 a2) / s_b.
void lyapunov_coefficients(const double a[2], double beta_norm2, double c[2]) noexcept;

// The direction of beta's part in block b (n = 4 or 5 entries), canonical: unit, first non-zero entry
// positive; empty when the part is zero.
std::vector<double> shape_direction(const Eigen::VectorXd& part);
// beta's part in block b, with `size` entries: beta's entries 2 i + b. Of an 8-entry beta (a
// constraint of x) with size 5 (integral action) the integrator's entry is 0; a 10-entry beta
// (a normal of the augmented state, as a torque constraint's) gives it.
Eigen::VectorXd block_part(const Eigen::VectorXd& beta, int block, int size);

// The whole P (beta.size() square: 8, or 10 on the augmented state) that `node` gives the
// direction beta, normalised to beta^T P^-1 beta = 1: P = sum_b c_b E_b Q_kb^-1 E_b^T with k_b
// the key of beta's part in block b and c_b from lyapunov_coefficients, the P the constraint set's
// block forms evaluate. Empty (0 x 0) when a part has no key in the table.
Eigen::MatrixXd node_lyapunov_matrix(const LyapunovTable& table, const LyapunovNode& node, const Eigen::VectorXd& beta);

}  // namespace boomgov
