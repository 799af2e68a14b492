#pragma once
// The compiled constraints arranged for fast evaluation of the dynamic safety margin (paper
// eqs 22-24). Built once from an artifact (allocates); evaluation allocates nothing.
//
// Two structures make it fast without changing the result:
//  - Lyapunov forms: the compiler's P are block scalings of a few block "shapes" (docs/erg.md),
//    so V_i = a_i q_s1 + b_i q_s2 with q_s = e_b^T S e_b computed once per state; a P without
//    that structure is evaluated in full. With the artifact's Lyapunov tables the shapes and the
//    scalings are those of the selected load case's node serving v's pitch (lyapunov_table.hpp);
//    without them they are detected in each constraint's own P (one node). The blocks are 4 x 4 of the error
//    e = x - x_v, or, with integral action, 5 x 5 of the augmented error (x - x_v, xi) (the
//    integrator xi3 joins the (theta1, theta3) block, xi4 the (theta2, theta4) block).
//  - A grid over v = (theta3, theta4) lists, per cell, the polygons that may come closer than
//    `near_distance` to a reference in the cell. Every other polygon has a half-plane at least
//    near_distance from v, so its margin is at least near_distance^2 - V_bound: when that exceeds
//    the minimum found among the listed ones they are skipped, otherwise all are evaluated.
//
// For the navigation field (one repulsion per obstacle, docs/erg.md) the polygons are also
// grouped: polygons that list a common obstacle, or that touch, are one group; each cell's list
// and the list of all polygons are ordered by group.

#include <algorithm>
#include <array>
#include <string>
#include <vector>

#include "boomgov/runtime/artifact.hpp"

namespace boomgov {

class ConstraintSet {
 public:
  explicit ConstraintSet(const Artifact& artifact);

  // The most block shapes a node may have (the artifact's validation refuses more).
  static constexpr int kMaxShapesPerNode = 16;

  struct HalfPlane {
    Vector8 beta = Vector8::Zero();
    double d = 0.0;
    Vector2 beta_v = Vector2::Zero();  // the part acting on v = (theta3, theta4)
    double beta_v_norm = 0.0;          // 0 for constraints that do not involve v (swing)
    int shape[2] = {-1, -1};           // block shapes (a node's), -1: use the full P
    int index = 0;                     // constraints then edges: its row of the scalings
    Matrix8 P = Matrix8::Identity();
    Matrix10 P_augmented = Matrix10::Identity();  // with integral action, instead of P
  };
  struct Polygon {
    int first_edge = 0, edge_count = 0;  // edge l joins vertex l to vertex l + 1
    int first_vertex = 0;
    double orientation = 1.0;  // +1: the vertices run counter-clockwise in (theta3, theta4), -1: clockwise
  };
  // Two cheap outer bounds of a polygon: the disc round its vertex centroid and its axis-aligned
  // box (a thin diagonal piece is tighter in the first, a long axis-aligned one in the second).
  struct Bounds {
    Vector2 centre = Vector2::Zero();
    double radius = 0.0;
    Vector2 lo = Vector2::Zero(), hi = Vector2::Zero();
  };

  // Which polygons an evaluation looked at: a cell's list, or all of them (for margin(), all
  // with begin = end = nullptr; for near(), all as a list ordered by group).
  struct Evaluated {
    const int* begin = nullptr;
    const int* end = nullptr;
    bool all = true;
  };
  // min(min_i Delta_i, min_j max_l Delta_jl) without the gain k, the limiting constraint
  // (0..n-1 stand-alone, n + j polygon j), and which polygons it looked at.
  double margin(const Vector8& x, const Vector2& v, int& limiting, Evaluated& evaluated) const noexcept;
  // The same on the augmented state with the inner loop's integrator xi (integral action; the
  // first form is this one with xi = 0). Without integral action xi is ignored.
  double margin(const Vector8& x, const Vector2& xi, const Vector2& v, int& limiting, Evaluated& evaluated) const noexcept;
  bool integral() const noexcept { return integral_; }
  // V_i(x - x_v [, xi]) of stand-alone constraint i, with the P margin() uses at v.
  double lyapunov_form(std::size_t i, const Vector8& x, const Vector2& xi, const Vector2& v) const noexcept;
  // Euclidean distance from v to convex polygon j (0 inside) and the unit direction from its
  // nearest point to v. Never below max_l of the edges' distances, so a polygon left out of an
  // evaluation is at least near_distance() away.
  double polygon_distance(std::size_t j, const Vector2& v, Vector2& away) const noexcept;
  // A lower bound of polygon_distance(j, v) at the cost of two norms: the larger of the
  // distances to the disc round the polygon's vertex centroid that holds all its vertices and to
  // its axis-aligned box (each 0 inside).
  double polygon_distance_bound(std::size_t j, const Vector2& v) const noexcept {
    const Bounds& b = bounds_[j];
    const Vector2 outside = (b.lo - v).cwiseMax(v - b.hi).cwiseMax(0.0);
    return std::max({(v - b.centre).norm() - b.radius, outside.norm(), 0.0});
  }

  // The polygons that may lie within near_distance() >= zeta of v (a cell's list; all of them
  // outside the grid), ordered by group: each group's pieces are contiguous. Every polygon left
  // out is farther than near_distance() from v.
  Evaluated near(const Vector2& v) const noexcept;
  // The obstacle group of polygon j (0 .. group_count() - 1).
  int group(std::size_t j) const noexcept { return group_[j]; }
  int group_count() const { return group_count_; }

  // Signed distance of v to a half-plane's boundary (positive on the admissible side).
  static double distance(const HalfPlane& h, const Vector2& v) noexcept {
    return (h.d - h.beta_v.dot(v)) / h.beta_v_norm;
  }
  // Whether the state satisfies every stand-alone constraint and lies inside no polygon.
  bool admissible(const Vector8& x) const noexcept { return violated(x) < 0; }
  // The first constraint x violates (margin()'s numbering: stand-alone i, n + j polygon j), -1 if none.
  int violated(const Vector8& x) const noexcept;

  const std::vector<HalfPlane>& constraints() const { return constraints_; }
  const std::vector<HalfPlane>& edges() const { return edges_; }
  // Each edge's half-plane on the angles alone (the compiler's constraints act on nothing else:
  // artifact validation), 40 bytes an edge instead of the 1.4 kB record: what the predictive
  // margin reads at every sample of its horizon.
  struct AngleRow {
    Eigen::Vector4d beta_q;  // beta on (theta1, theta2, theta3, theta4)
    double d;
  };
  const std::vector<AngleRow>& edge_rows() const { return edge_rows_; }
  const std::vector<Polygon>& polygons() const { return polygons_; }
  std::size_t polygon_count() const { return polygons_.size(); }
  int shape_count() const { return shapes_per_node_; }
  int node_count() const { return node_count_; }
  // The node serving v: the selected load case's (0 without tables).
  int node_of(const Vector2& v) const noexcept;
  // The load case whose Lyapunov table the margin uses (Artifact::load_cases' index; 0 first;
  // ignored without tables or out of range). The governor selects its payload's case.
  void select_load_case(std::size_t k) noexcept;
  std::size_t load_case() const noexcept { return load_case_; }
  double near_distance() const { return near_distance_; }

 private:
  struct Shape {
    int block;
    Eigen::Matrix4d S;                    // without integral action
    Eigen::Matrix<double, 5, 5> S5;       // with: the block's 5 x 5
  };

  HalfPlane make(const LinearConstraint& c, int index);
  template <int N>
  bool find_shapes(const Eigen::Matrix<double, N, N>& P, HalfPlane& h);
  // The node-by-node shapes and scalings of the artifact's tables, case after case.
  void use_tables(const std::vector<LyapunovTable>& tables);
  // E: the error Vector8 e = x - x_v, or Vector10 (e, xi) with integral action.
  template <typename E>
  double margin_of(const E& e, const Vector2& v, int& limiting, Evaluated& evaluated) const noexcept;
  template <typename E>
  void shape_values(int node, const E& e, double* q) const noexcept;
  // `scale`: the node's row of scalings (scales_ + node * 2 * half-planes).
  template <typename E>
  double lyapunov(const HalfPlane& h, const E& e, const double* q, const double* scale) const noexcept;
  // lyapunov() of edge `edge` from edge_terms_ (edges_ only where it has no shapes).
  template <typename E>
  double edge_lyapunov(std::size_t edge, const E& e, const double* q, const double* scale) const noexcept;
  template <typename E>
  double polygon_margin(std::size_t j, const Vector2& v, const E& e, const double* q, const double* scale, double enough) const noexcept;
  int cell_of(const Vector2& v) const noexcept;
  // The node's row of scalings: two per half-plane, constraints then edges.
  const double* node_scales(int node) const noexcept {
    return scales_.data() + static_cast<std::size_t>(node) * (constraints_.size() + edges_.size()) * 2;
  }
  void make_groups(const Artifact& artifact);
  bool touch(std::size_t a, std::size_t b) const noexcept;

  bool integral_ = false;  // the artifact's P are the augmented ones (x - x_v, xi)
  bool use_table_ = false;  // the artifact has Lyapunov tables
  // Shapes node by node (shapes_per_node_ each), and per node, per half-plane, its two block
  // scalings; one node without tables. Per load case its nodes (first, count), and the one selected.
  std::vector<Shape> shapes_;
  int node_count_ = 1, shapes_per_node_ = 0;
  std::vector<double> scales_;
  std::vector<double> node_upper_;  // each node's serves[1]
  std::vector<std::array<int, 2>> case_nodes_;
  std::size_t load_case_ = 0;
  std::vector<HalfPlane> constraints_, edges_;
  std::vector<Polygon> polygons_;
  std::vector<Bounds> bounds_;  // per polygon, for polygon_distance_bound
  // What the margin and the distances read of each edge, contiguous: a HalfPlane carries its
  // 8 x 8 and 10 x 10 P (1.4 kB), and walking edges_ missed the cache on a scanned site.
  struct EdgeTerm {
    Vector2 beta_v;
    double d, beta_v_norm;
    double edge_length;  // |vertex l + 1 - vertex l|
    int shape[2];
    int index;
  };
  std::vector<EdgeTerm> edge_terms_;
  std::vector<AngleRow> edge_rows_;
  std::vector<Vector2> vertices_;
  // Bound of V over every edge: sum_s max_scale[node][s] q_s + full_lambda |e|^2.
  std::vector<double> max_scale_;
  double full_lambda_ = 0.0;
  // The grid (CSR lists of polygon indices per cell).
  double near_distance_ = 0.0, cell_ = 0.0, origin3_ = 0.0, origin4_ = 0.0;
  int cells3_ = 0, cells4_ = 0;
  std::vector<int> cell_start_, cell_items_;
  // Obstacle groups: per polygon, and every polygon ordered by group.
  std::vector<int> group_, by_group_;
  int group_count_ = 0;
};

}  // namespace boomgov
