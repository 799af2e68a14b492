#include "boomgov/runtime/constraint_set.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>

namespace boomgov {

ConstraintSet::HalfPlane ConstraintSet::make(const LinearConstraint& c, int index) {
  HalfPlane h;
  h.index = index;
  h.beta = c.beta;
  h.d = c.d;
  h.P = c.P;
  h.P_augmented = c.P_augmented;
  h.beta_v = Vector2(c.beta(2), c.beta(3));
  h.beta_v_norm = h.beta_v.norm();
  if (!use_table_) {
    if (integral_) find_shapes<10>(c.P_augmented, h);
    else find_shapes<8>(c.P, h);
  }
  return h;
}

// Block structure P = blockdiag(a S1, b S2) with S from the shape list (block b holds the
// states 2 i + b); h keeps shape -1 (the full P) when P has another structure.
template <int N>
bool ConstraintSet::find_shapes(const Eigen::Matrix<double, N, N>& P, HalfPlane& h) {
  constexpr int n = N / 2;
  using Block = Eigen::Matrix<double, n, n>;
  auto block_of = [&](int a, int b) {
    Block out;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) out(i, j) = P(2 * i + a, 2 * j + b);
    return out;
  };
  const double scale = P.cwiseAbs().maxCoeff();
  if (block_of(0, 1).cwiseAbs().maxCoeff() > 1e-12 * scale) return false;
  int shape[2];
  double norm[2];
  for (int b = 0; b < 2; ++b) {
    const Block B = block_of(b, b);
    norm[b] = B.norm();
    const Block S = B / norm[b];
    shape[b] = -1;
    for (std::size_t s = 0; s < shapes_.size(); ++s) {
      double distance = 0.0;
      if constexpr (N == 10) distance = (shapes_[s].S5 - S).norm();
      else distance = (shapes_[s].S - S).norm();
      if (shapes_[s].block == b && distance <= 1e-9) shape[b] = static_cast<int>(s);
    }
    if (shape[b] < 0) {
      if (static_cast<int>(shapes_.size()) >= kMaxShapesPerNode) return false;
      Shape added{b, Eigen::Matrix4d::Zero(), Eigen::Matrix<double, 5, 5>::Zero()};
      if constexpr (N == 10) added.S5 = S;
      else added.S = S;
      shapes_.push_back(added);
      shape[b] = static_cast<int>(shapes_.size()) - 1;
    }
  }
  for (int b = 0; b < 2; ++b) {
    h.shape[b] = shape[b];
    scales_[2 * static_cast<std::size_t>(h.index) + static_cast<std::size_t>(b)] = norm[b];
  }
  return true;
}

// Each half-plane's P at node n (docs/erg.md, "Lyapunov sets per load case"): its blocks' keys
// by beta's parts, the scalings from the node's Q (lyapunov_coefficients). The nodes of every
// load case's table follow one another (case_nodes_). A half-plane whose part has no key
// (refused by the artifact's validation) keeps its own full P.
void ConstraintSet::use_tables(const std::vector<LyapunovTable>& tables) {
  const LyapunovTable& table = tables.front();  // the keys (one list for every case)
  std::vector<const LyapunovNode*> all;
  for (const LyapunovTable& t : tables) {
    case_nodes_.push_back({static_cast<int>(all.size()), static_cast<int>(t.nodes.size())});
    for (const LyapunovNode& node : t.nodes) all.push_back(&node);
  }
  node_count_ = static_cast<int>(all.size());
  shapes_per_node_ = static_cast<int>(table.keys.size());
  const std::size_t count = constraints_.size() + edges_.size();
  scales_.assign(static_cast<std::size_t>(node_count_) * count * 2, 0.0);
  const int n = integral_ ? 5 : 4;
  for (const LyapunovNode* node : all) {
    node_upper_.push_back(node->serves[1]);
    for (std::size_t k = 0; k < table.keys.size(); ++k) {
      Shape shape{table.keys[k].block, Eigen::Matrix4d::Zero(), Eigen::Matrix<double, 5, 5>::Zero()};
      const Eigen::MatrixXd S = node->Q[k].inverse();
      if (integral_) shape.S5 = 0.5 * (S + S.transpose());
      else shape.S = 0.5 * (S + S.transpose());
      shapes_.push_back(shape);
    }
  }
  auto assign = [&](HalfPlane& h) {
    double part_norm2[2] = {0.0, 0.0};
    for (int b = 0; b < 2; ++b) {
      const Eigen::VectorXd part = block_part(h.beta, b, n);
      part_norm2[b] = part.squaredNorm();
      h.shape[b] = table.key_of(b, shape_direction(part));
    }
    if (h.shape[0] < 0 || h.shape[1] < 0) {
      h.shape[0] = h.shape[1] = -1;
      return;
    }
    for (int node = 0; node < node_count_; ++node) {
      double a[2], c[2];
      for (int b = 0; b < 2; ++b) {
        const LyapunovShapeKey& key = table.keys[static_cast<std::size_t>(h.shape[b])];
        if (key.direction.empty()) {
          a[b] = 0.0;
          continue;
        }
        const Eigen::VectorXd unit = Eigen::Map<const Eigen::VectorXd>(key.direction.data(), n);
        a[b] = part_norm2[b] * unit.dot(all[static_cast<std::size_t>(node)]->Q[static_cast<std::size_t>(h.shape[b])] * unit);
      }
      lyapunov_coefficients(a, part_norm2[0] + part_norm2[1], c);
      for (int b = 0; b < 2; ++b)
        scales_[(static_cast<std::size_t>(node) * count + static_cast<std::size_t>(h.index)) * 2 + static_cast<std::size_t>(b)] = c[b];
    }
  };
  for (HalfPlane& h : constraints_) assign(h);
  for (HalfPlane& h : edges_) assign(h);
}

int ConstraintSet::node_of(const Vector2& v) const noexcept {
  if (case_nodes_.empty()) return 0;
  const auto [first, count] = case_nodes_[load_case_];
  if (count <= 1) return first;  // (the loader refuses a table without nodes)
  const auto begin = node_upper_.begin() + first;
  return static_cast<int>(std::upper_bound(begin, begin + (count - 1), v(0)) - node_upper_.begin());
}

void ConstraintSet::select_load_case(std::size_t k) noexcept {
  if (k < case_nodes_.size()) load_case_ = k;
}

ConstraintSet::ConstraintSet(const Artifact& artifact)
    : integral_(artifact.integral.enabled), use_table_(!artifact.lyapunov_tables.empty()) {
  std::size_t count = artifact.constraints.size();
  for (const PolygonConstraint& p : artifact.polygons) count += p.edges.size();
  scales_.assign(2 * count, 0.0);
  int index = 0;
  for (const LinearConstraint& c : artifact.constraints) constraints_.push_back(make(c, index++));
  for (const PolygonConstraint& p : artifact.polygons) {
    polygons_.push_back({static_cast<int>(edges_.size()), static_cast<int>(p.edges.size()), static_cast<int>(vertices_.size())});
    for (const int e : p.edges) edges_.push_back(make(artifact.edges[static_cast<std::size_t>(e)], index++));
    vertices_.insert(vertices_.end(), p.vertices.begin(), p.vertices.end());
    Bounds b;
    b.lo = b.hi = p.vertices.front();
    for (const Vector2& vertex : p.vertices) {
      b.centre += vertex / static_cast<double>(p.vertices.size());
      b.lo = b.lo.cwiseMin(vertex);
      b.hi = b.hi.cwiseMax(vertex);
    }
    for (const Vector2& vertex : p.vertices) b.radius = std::max(b.radius, (vertex - b.centre).norm());
    // Widened for rounding: never above the distance.
    b.radius = b.radius * (1.0 + 1e-12) + 1e-12;
    b.lo.array() -= 1e-12;
    b.hi.array() += 1e-12;
    bounds_.push_back(b);
  }
  if (use_table_) use_tables(artifact.lyapunov_tables);
  else shapes_per_node_ = static_cast<int>(shapes_.size());
  for (Polygon& p : polygons_) {
    double area2 = 0.0;  // twice the signed area
    for (int l = 0; l < p.edge_count; ++l) {
      const Vector2& a = vertices_[static_cast<std::size_t>(p.first_vertex + l)];
      const Vector2& b = vertices_[static_cast<std::size_t>(p.first_vertex + (l + 1) % p.edge_count)];
      area2 += a(0) * b(1) - a(1) * b(0);
      const HalfPlane& h = edges_[static_cast<std::size_t>(p.first_edge + l)];
      edge_terms_.push_back({h.beta_v, h.d, h.beta_v_norm, (b - a).norm(), {h.shape[0], h.shape[1]}, h.index});
      edge_rows_.push_back({h.beta.head<4>(), h.d});
    }
    p.orientation = area2 < 0.0 ? -1.0 : 1.0;
  }
  const std::size_t per_node = static_cast<std::size_t>(shapes_per_node_);
  max_scale_.assign(static_cast<std::size_t>(node_count_) * per_node, 0.0);
  for (const HalfPlane& h : edges_) {
    if (h.shape[0] < 0) {
      const double lambda = integral_ ? Eigen::SelfAdjointEigenSolver<Matrix10>(h.P_augmented).eigenvalues().maxCoeff()
                                      : Eigen::SelfAdjointEigenSolver<Matrix8>(h.P).eigenvalues().maxCoeff();
      full_lambda_ = std::max(full_lambda_, lambda);
      continue;
    }
    for (std::size_t node = 0; node < static_cast<std::size_t>(node_count_); ++node)
      for (int b = 0; b < 2; ++b) {
        double& m = max_scale_[node * per_node + static_cast<std::size_t>(h.shape[b])];
        m = std::max(m, scales_[(node * count + static_cast<std::size_t>(h.index)) * 2 + static_cast<std::size_t>(b)]);
      }
  }
  make_groups(artifact);
  if (polygons_.empty()) return;

  // The grid: cells of near_distance/2 over the pitch limits and the polygons' yaw extent.
  near_distance_ = std::max({artifact.erg.zeta, 3.0 * artifact.limits.swing_limit, 0.1});
  cell_ = 0.5 * near_distance_;
  double lo4 = std::numeric_limits<double>::infinity(), hi4 = -lo4;
  for (const PolygonConstraint& p : artifact.polygons)
    for (const Vector2& vertex : p.vertices) {
      lo4 = std::min(lo4, vertex(1));
      hi4 = std::max(hi4, vertex(1));
    }
  origin3_ = artifact.limits.theta3_min - near_distance_;
  origin4_ = lo4 - near_distance_;
  cells3_ = static_cast<int>(std::ceil((artifact.limits.theta3_max + near_distance_ - origin3_) / cell_));
  cells4_ = static_cast<int>(std::ceil((hi4 + near_distance_ - origin4_) / cell_));
  std::vector<std::vector<int>> lists(static_cast<std::size_t>(cells3_) * static_cast<std::size_t>(cells4_));
  // Every cell is tested (not only those near a polygon's bounding box): near a sharp vertex the
  // region where all of a polygon's half-planes are closer than near_distance reaches far out.
  for (std::size_t j = 0; j < polygons_.size(); ++j) {
    for (int i3 = 0; i3 < cells3_; ++i3)
      for (int i4 = 0; i4 < cells4_; ++i4) {
        // Lower bound over the cell of max_l (d_l - beta_l^T x_v) = sqrt(Gamma_l): it is linear,
        // so a cell's minimum is at a corner.
        double bound = -std::numeric_limits<double>::infinity();
        for (int l = 0; l < polygons_[j].edge_count && bound < near_distance_; ++l) {
          const HalfPlane& h = edges_[static_cast<std::size_t>(polygons_[j].first_edge + l)];
          double corner_min = std::numeric_limits<double>::infinity();
          for (int c = 0; c < 4; ++c) {
            const Vector2 corner(origin3_ + (i3 + (c & 1)) * cell_, origin4_ + (i4 + (c >> 1)) * cell_);
            corner_min = std::min(corner_min, h.d - h.beta_v.dot(corner));
          }
          bound = std::max(bound, corner_min);
        }
        if (bound < near_distance_) lists[static_cast<std::size_t>(i3) * static_cast<std::size_t>(cells4_) + static_cast<std::size_t>(i4)].push_back(static_cast<int>(j));
      }
  }
  cell_start_.push_back(0);
  for (std::vector<int>& list : lists) {
    std::stable_sort(list.begin(), list.end(), [&](int a, int b) { return group_[static_cast<std::size_t>(a)] < group_[static_cast<std::size_t>(b)]; });
    cell_items_.insert(cell_items_.end(), list.begin(), list.end());
    cell_start_.push_back(static_cast<int>(cell_items_.size()));
  }
}

// Separating axes of convex polygons: a and b are disjoint iff one has an edge with the other
// wholly outside it. Closer than kContact [rad] counts as touching (pieces of one image share
// their column edges up to rounding).
bool ConstraintSet::touch(std::size_t a, std::size_t b) const noexcept {
  constexpr double kContact = 1e-7;
  auto separates = [&](const Polygon& p, const Polygon& q) {
    for (int l = 0; l < p.edge_count; ++l) {
      const HalfPlane& h = edges_[static_cast<std::size_t>(p.first_edge + l)];
      double nearest = std::numeric_limits<double>::infinity();
      for (int k = 0; k < q.edge_count; ++k)
        nearest = std::min(nearest, h.d - h.beta_v.dot(vertices_[static_cast<std::size_t>(q.first_vertex + k)]));
      if (nearest > kContact) return true;
    }
    return false;
  };
  return !separates(polygons_[a], polygons_[b]) && !separates(polygons_[b], polygons_[a]);
}

// One group per obstacle as the field sees it (docs/erg.md, "Navigation field"): polygons that
// list a common obstacle (in any family or yaw copy, merged pieces joining their obstacles) or
// that touch are one group (union-find); ids in the order of each group's first polygon.
void ConstraintSet::make_groups(const Artifact& artifact) {
  const std::size_t n = polygons_.size();
  std::vector<std::size_t> parent(n);
  std::iota(parent.begin(), parent.end(), std::size_t{0});
  auto root = [&](std::size_t i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  };
  auto join = [&](std::size_t a, std::size_t b) {
    a = root(a), b = root(b);
    parent[std::max(a, b)] = std::min(a, b);
  };
  std::map<std::string, std::size_t> first;
  for (std::size_t j = 0; j < n; ++j)
    for (const std::string& name : artifact.polygons[j].obstacles)
      if (const auto [it, inserted] = first.emplace(name, j); !inserted) join(it->second, j);
  // Contact: a sweep over the pitch extents, then the yaw extents, then the separating axes.
  std::vector<std::array<double, 4>> extent(n);  // lo3, hi3, lo4, hi4
  for (std::size_t j = 0; j < n; ++j) {
    const Polygon& p = polygons_[j];
    extent[j] = {std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
                 std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
    for (int k = 0; k < p.edge_count; ++k) {
      const Vector2& vertex = vertices_[static_cast<std::size_t>(p.first_vertex + k)];
      extent[j] = {std::min(extent[j][0], vertex(0)), std::max(extent[j][1], vertex(0)), std::min(extent[j][2], vertex(1)),
                   std::max(extent[j][3], vertex(1))};
    }
  }
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return extent[a][0] < extent[b][0]; });
  constexpr double kSlack = 1e-6;  // [rad] wider than touch()'s contact distance
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t k = i + 1; k < n && extent[order[k]][0] <= extent[order[i]][1] + kSlack; ++k) {
      const std::size_t a = order[i], b = order[k];
      if (extent[a][2] <= extent[b][3] + kSlack && extent[b][2] <= extent[a][3] + kSlack && root(a) != root(b) && touch(a, b)) join(a, b);
    }
  group_.assign(n, -1);
  std::vector<int> id(n, -1);
  for (std::size_t j = 0; j < n; ++j) {
    int& g = id[root(j)];
    if (g < 0) g = group_count_++;
    group_[j] = g;
  }
  by_group_.resize(n);
  std::iota(by_group_.begin(), by_group_.end(), 0);
  std::stable_sort(by_group_.begin(), by_group_.end(), [&](int a, int b) { return group_[static_cast<std::size_t>(a)] < group_[static_cast<std::size_t>(b)]; });
}

ConstraintSet::Evaluated ConstraintSet::near(const Vector2& v) const noexcept {
  const int cell = cell_of(v);
  if (cell < 0) return {by_group_.data(), by_group_.data() + by_group_.size(), true};
  return {cell_items_.data() + cell_start_[static_cast<std::size_t>(cell)],
          cell_items_.data() + cell_start_[static_cast<std::size_t>(cell) + 1], false};
}

int ConstraintSet::cell_of(const Vector2& v) const noexcept {
  if (cells3_ == 0) return -1;
  const double f3 = (v(0) - origin3_) / cell_, f4 = (v(1) - origin4_) / cell_;
  if (!(f3 >= 0.0 && f4 >= 0.0 && f3 < cells3_ && f4 < cells4_)) return -1;
  return static_cast<int>(f3) * cells4_ + static_cast<int>(f4);
}

template <typename E>
void ConstraintSet::shape_values(int node, const E& e, double* q) const noexcept {
  const Shape* shapes = shapes_.data() + static_cast<std::size_t>(node) * static_cast<std::size_t>(shapes_per_node_);
  for (int s = 0; s < shapes_per_node_; ++s) {
    if constexpr (E::RowsAtCompileTime == 10) {
      const int b = shapes[s].block;
      const Eigen::Matrix<double, 5, 1> eb(e(b), e(2 + b), e(4 + b), e(6 + b), e(8 + b));
      q[s] = eb.dot(shapes[s].S5 * eb);
    } else {
      const int* index = kBlockIndices[shapes[s].block];
      const Eigen::Vector4d eb(e(index[0]), e(index[1]), e(index[2]), e(index[3]));
      q[s] = eb.dot(shapes[s].S * eb);
    }
  }
}

template <typename E>
double ConstraintSet::lyapunov(const HalfPlane& h, const E& e, const double* q, const double* scale) const noexcept {
  if (h.shape[0] < 0) {
    if constexpr (E::RowsAtCompileTime == 10) return e.dot(h.P_augmented * e);
    else return e.dot(h.P * e);
  }
  const double* row = scale + 2 * h.index;
  return row[0] * q[h.shape[0]] + row[1] * q[h.shape[1]];
}

template <typename E>
double ConstraintSet::edge_lyapunov(std::size_t edge, const E& e, const double* q, const double* scale) const noexcept {
  const EdgeTerm& t = edge_terms_[edge];
  if (t.shape[0] < 0) return lyapunov(edges_[edge], e, q, scale);
  const double* row = scale + 2 * t.index;
  return row[0] * q[t.shape[0]] + row[1] * q[t.shape[1]];
}

// Delta_l = max(d - beta^T x_v, 0)^2 - V_l (eq 22, the sign kept; beta^T P^-1 beta = 1). The
// max stops at the first edge that reaches `enough`: the caller's minimum so far, which a
// polygon at or above it cannot lower (exact; on a scanned site most pieces near v stop there).
template <typename E>
double ConstraintSet::polygon_margin(std::size_t j, const Vector2& v, const E& e, const double* q, const double* scale,
                                     double enough) const noexcept {
  const Polygon& p = polygons_[j];
  double best = -std::numeric_limits<double>::infinity();
  for (int l = 0; l < p.edge_count && best < enough; ++l) {
    const std::size_t edge = static_cast<std::size_t>(p.first_edge + l);
    const EdgeTerm& h = edge_terms_[edge];
    const double threshold = std::max(h.d - h.beta_v.dot(v), 0.0);
    best = std::max(best, threshold * threshold - edge_lyapunov(edge, e, q, scale));
  }
  return best;
}

double ConstraintSet::polygon_distance(std::size_t j, const Vector2& v, Vector2& away) const noexcept {
  const Polygon& p = polygons_[j];
  bool inside = true;
  double best = std::numeric_limits<double>::infinity();  // squared
  Vector2 nearest_offset = Vector2::Zero();
  int nearest_edge = p.first_edge;
  // The nearest point of a convex polygon to a v outside it lies on an edge whose line has v on
  // its outer side (at a vertex, on one of its two edges at least), so an edge with v more than
  // kInner inside its line is not projected on: about half of them. Only where that leaves
  // none (v inside) every edge is.
  constexpr double kInner = 1e-9;  // [rad], far above the cross product's rounding
  for (const bool skip_inner : {true, false}) {
    for (int l = 0; l < p.edge_count; ++l) {
      const Vector2& a = vertices_[static_cast<std::size_t>(p.first_vertex + l)];
      const Vector2& b = vertices_[static_cast<std::size_t>(p.first_vertex + (l + 1) % p.edge_count)];
      const Vector2 ab = b - a;
      if (skip_inner) {
        const EdgeTerm& h = edge_terms_[static_cast<std::size_t>(p.first_edge + l)];
        inside = inside && h.d - h.beta_v.dot(v) < 0.0;
        // |ab| times how far v lies outside the edge's line.
        const double outward = p.orientation * (ab(1) * (v(0) - a(0)) - ab(0) * (v(1) - a(1)));
        if (outward < -kInner * h.edge_length) continue;
      }
      const double t = std::clamp((v - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
      const Vector2 offset = v - (a + t * ab);
      const double squared = offset.squaredNorm();  // one square root per piece, not per edge
      if (squared < best) {
        best = squared;
        nearest_offset = offset;
        nearest_edge = p.first_edge + l;
      }
    }
    if (best < std::numeric_limits<double>::infinity()) break;
  }
  const double distance = std::sqrt(best);
  // On the boundary itself, the edge's outward normal.
  const EdgeTerm& h = edge_terms_[static_cast<std::size_t>(nearest_edge)];
  away = distance > 0.0 ? Vector2(nearest_offset / distance) : Vector2(-h.beta_v / h.beta_v_norm);
  return inside ? 0.0 : distance;
}

double ConstraintSet::margin(const Vector8& x, const Vector2& v, int& limiting, Evaluated& evaluated) const noexcept {
  return margin(x, Vector2::Zero(), v, limiting, evaluated);
}

double ConstraintSet::margin(const Vector8& x, const Vector2& xi, const Vector2& v, int& limiting, Evaluated& evaluated) const noexcept {
  Vector8 e = x;
  e(2) -= v(0);
  e(3) -= v(1);
  if (!integral_) return margin_of(e, v, limiting, evaluated);
  Vector10 augmented;
  augmented << e, xi;
  return margin_of(augmented, v, limiting, evaluated);
}

template <typename E>
double ConstraintSet::margin_of(const E& e, const Vector2& v, int& limiting, Evaluated& evaluated) const noexcept {
  double q[kMaxShapesPerNode];
  const int node = node_of(v);
  shape_values(node, e, q);
  const double* scale = node_scales(node);
  const double* max_scale = max_scale_.data() + static_cast<std::size_t>(node) * static_cast<std::size_t>(shapes_per_node_);
  double best = std::numeric_limits<double>::infinity();
  limiting = -1;
  for (std::size_t i = 0; i < constraints_.size(); ++i) {
    const HalfPlane& h = constraints_[i];
    const double threshold = std::max(h.d - h.beta_v.dot(v), 0.0);
    const double m = threshold * threshold - lyapunov(h, e, q, scale);
    if (m < best) {
      best = m;
      limiting = static_cast<int>(i);
    }
  }
  const int n = static_cast<int>(constraints_.size());
  auto visit = [&](std::size_t j) {
    const double m = polygon_margin(j, v, e, q, scale, best);
    if (m < best) {
      best = m;
      limiting = n + static_cast<int>(j);
    }
  };
  const int cell = cell_of(v);
  if (cell >= 0) {
    evaluated = {cell_items_.data() + cell_start_[static_cast<std::size_t>(cell)],
                 cell_items_.data() + cell_start_[static_cast<std::size_t>(cell) + 1], false};
    for (const int* j = evaluated.begin; j != evaluated.end; ++j) visit(static_cast<std::size_t>(*j));
    // Unlisted polygons have a half-plane at least near_distance from v.
    double v_bound = full_lambda_ * e.squaredNorm();
    for (int s = 0; s < shapes_per_node_; ++s) v_bound += max_scale[s] * q[s];
    if (near_distance_ * near_distance_ - v_bound > best) return best;
  }
  evaluated = {nullptr, nullptr, true};
  for (std::size_t j = 0; j < polygons_.size(); ++j) visit(j);
  return best;
}

double ConstraintSet::lyapunov_form(std::size_t i, const Vector8& x, const Vector2& xi, const Vector2& v) const noexcept {
  Vector8 e = x;
  e(2) -= v(0);
  e(3) -= v(1);
  const int node = node_of(v);
  double q[kMaxShapesPerNode];
  const double* scale = node_scales(node);
  if (!integral_) {
    shape_values(node, e, q);
    return lyapunov(constraints_[i], e, q, scale);
  }
  Vector10 augmented;
  augmented << e, xi;
  shape_values(node, augmented, q);
  return lyapunov(constraints_[i], augmented, q, scale);
}

int ConstraintSet::violated(const Vector8& x) const noexcept {
  const int n = static_cast<int>(constraints_.size());
  for (int i = 0; i < n; ++i)
    if (constraints_[static_cast<std::size_t>(i)].beta.dot(x) > constraints_[static_cast<std::size_t>(i)].d) return i;
  for (std::size_t j = 0; j < polygons_.size(); ++j) {
    const Polygon& p = polygons_[j];
    bool inside = true;
    for (int l = 0; l < p.edge_count && inside; ++l) {
      const HalfPlane& h = edges_[static_cast<std::size_t>(p.first_edge + l)];
      inside = h.beta.dot(x) > h.d;
    }
    if (inside) return n + static_cast<int>(j);
  }
  return -1;
}

}  // namespace boomgov
