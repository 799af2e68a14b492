#include "artifact_pitch_table.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>

#include "boomgov/runtime/artifact_fields.hpp"
#include "boomgov/runtime/closed_loop.hpp"
#include "boomgov/runtime/constraint_set.hpp"
#include "boomgov/runtime/torque_constraints.hpp"

namespace boomgov {

using nlohmann::json;
using namespace artifact_fields;

namespace {

json range_json(const std::array<double, 2>& r) { return json::array({r[0], r[1]}); }

std::array<double, 2> range(const json& j, const std::string& key, const std::string& path) {
  const Eigen::Vector2d r = vector<2>(at(j, key, path), join(path, key));
  return {r(0), r(1)};
}

}  // namespace

void write_lyapunov_tables(const Artifact& a, json& lyapunov) {
  if (a.lyapunov_tables.empty()) return;  // absent: every constraint's own P
  json keys = json::array();
  for (const LyapunovShapeKey& k : a.lyapunov_tables.front().keys) keys.push_back({{"block", k.block}, {"direction", k.direction}});
  json cases = json::array();
  for (const LyapunovTable& table : a.lyapunov_tables) {
    json nodes = json::array();
    for (const LyapunovNode& n : table.nodes) {
      json shapes = json::array();
      for (const Eigen::MatrixXd& Q : n.Q) {
        json rows = json::array();
        for (Eigen::Index r = 0; r < Q.rows(); ++r) {
          json row = json::array();
          for (Eigen::Index c = 0; c < Q.cols(); ++c) row.push_back(Q(r, c));
          rows.push_back(row);
        }
        shapes.push_back(rows);
      }
      nodes.push_back({{"pitch", n.pitch}, {"decay_rate", n.decay_rate}, {"certified", range_json(n.certified)},
                       {"serves", range_json(n.serves)}, {"Q", shapes}});
    }
    json uncertified = json::array();
    for (const UncertifiedPitch& u : table.uncertified) uncertified.push_back({{"pitch", range_json(u.pitch)}, {"reason", u.reason}});
    cases.push_back({{"nodes", nodes}, {"uncertified", uncertified}});
  }
  lyapunov["scheme"] = to_string(a.lyapunov_scheme);
  lyapunov["keys"] = keys;
  lyapunov["load_cases"] = cases;
}

namespace {

LyapunovTable case_table(const json& j, const std::string& path, const std::vector<LyapunovShapeKey>& keys, int block_size) {
  LyapunovTable table;
  table.keys = keys;
  const json& nodes = array(j, "nodes", path);
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    const std::string np = indexed(join(path, "nodes"), i);
    LyapunovNode n;
    n.pitch = number(nodes[i], "pitch", np);
    n.decay_rate = number(nodes[i], "decay_rate", np);
    n.certified = range(nodes[i], "certified", np);
    n.serves = range(nodes[i], "serves", np);
    const json& shapes = array(nodes[i], "Q", np);
    if (shapes.size() != table.keys.size())
      throw FieldError{join(np, "Q"), "must have one matrix per key (" + std::to_string(table.keys.size()) + ")"};
    for (std::size_t s = 0; s < shapes.size(); ++s) {
      const std::string sp = indexed(join(np, "Q"), s);
      if (!shapes[s].is_array() || shapes[s].size() != static_cast<std::size_t>(block_size))
        throw FieldError{sp, "must have " + std::to_string(block_size) + " rows"};
      Eigen::MatrixXd Q(block_size, block_size);
      for (int r = 0; r < block_size; ++r) {
        const json& row = shapes[s][static_cast<std::size_t>(r)];
        if (!row.is_array() || row.size() != static_cast<std::size_t>(block_size))
          throw FieldError{sp, "row " + std::to_string(r) + " must have " + std::to_string(block_size) + " entries"};
        for (int c = 0; c < block_size; ++c) Q(r, c) = number(row[static_cast<std::size_t>(c)], sp);
      }
      n.Q.push_back(std::move(Q));
    }
    table.nodes.push_back(std::move(n));
  }
  const json& uncertified = array(j, "uncertified", path);
  for (std::size_t i = 0; i < uncertified.size(); ++i) {
    const std::string up = indexed(join(path, "uncertified"), i);
    table.uncertified.push_back({range(uncertified[i], "pitch", up), text(uncertified[i], "reason", up)});
  }
  return table;
}

}  // namespace

void read_lyapunov_tables(const json& lyapunov, Artifact& a) {
  const bool any = lyapunov.contains("scheme") || lyapunov.contains("keys") || lyapunov.contains("load_cases");
  if (!any) return;
  const std::string scheme = text(lyapunov, "scheme", "lyapunov");
  if (scheme == "design_pitch") a.lyapunov_scheme = LyapunovScheme::design_pitch;
  else if (scheme == "pitch_table") a.lyapunov_scheme = LyapunovScheme::pitch_table;
  else throw FieldError{"lyapunov.scheme", "must be \"design_pitch\" or \"pitch_table\""};
  const int block_size = a.integral.enabled ? 5 : 4;
  std::vector<LyapunovShapeKey> keys;
  const json& key_list = array(lyapunov, "keys", "lyapunov");
  for (std::size_t i = 0; i < key_list.size(); ++i) {
    const std::string kp = indexed("lyapunov.keys", i);
    LyapunovShapeKey k;
    k.block = whole(key_list[i], "block", kp, 0, 1);
    const json& direction = array(key_list[i], "direction", kp);
    if (!direction.empty() && direction.size() != static_cast<std::size_t>(block_size))
      throw FieldError{join(kp, "direction"), "must be empty or have " + std::to_string(block_size) + " entries"};
    for (const json& d : direction) k.direction.push_back(number(d, join(kp, "direction")));
    keys.push_back(std::move(k));
  }
  const json& cases = array(lyapunov, "load_cases", "lyapunov");
  for (std::size_t i = 0; i < cases.size(); ++i)
    a.lyapunov_tables.push_back(case_table(cases[i], indexed("lyapunov.load_cases", i), keys, block_size));
}

namespace {

// max eig of A_b Q + Q A_b^T for block b of the loop (A^T P + P A < 0 with P = Q^-1, congruent).
double decrease(const Eigen::MatrixXd& loop, int block, const Eigen::MatrixXd& Q) {
  const Eigen::Index n = Q.rows();
  Eigen::MatrixXd a(n, n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j) a(i, j) = loop(2 * i + block, 2 * j + block);
  const Eigen::MatrixXd L = a * Q + Q * a.transpose();
  return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(0.5 * (L + L.transpose()), Eigen::EigenvaluesOnly).eigenvalues().maxCoeff();
}

}  // namespace

void check_lyapunov_tables(const Artifact& a) {
  const int size = a.integral.enabled ? 5 : 4;
  auto loop = [&](const Controller& controller, double theta3v) {
    return a.integral.enabled ? Eigen::MatrixXd(augmented_closed_loop(controller, theta3v)) : Eigen::MatrixXd(closed_loop(controller, theta3v));
  };
  const std::vector<LyapunovTable>& tables = a.lyapunov_tables;
  if (tables.empty()) {
    // The compiler writes a table per case wherever the payload is not the nominal one measured
    // exactly and the loop decouples: stripping them would hand every case the nominal P.
    const bool nominal_only = a.load_cases.size() <= 1 && a.payload_accuracy == 0.0;
    if (!nominal_only && loop_decouples(loop(a.controller(), a.design_pitch)))
      refuse("lyapunov.load_cases", "missing: the load cases need their own Lyapunov shapes");
    return;
  }
  if (tables.size() != a.load_cases.size())
    refuse("lyapunov.load_cases", "must have one table per controller.load_cases entry (" + std::to_string(a.load_cases.size()) + ")");
  const std::vector<LyapunovShapeKey>& keys = tables.front().keys;
  if (keys.empty() || keys.size() > static_cast<std::size_t>(ConstraintSet::kMaxShapesPerNode))
    refuse("lyapunov.keys", "must list 1 .. " + std::to_string(ConstraintSet::kMaxShapesPerNode) + " shapes");
  for (std::size_t k = 0; k < keys.size(); ++k) {
    const LyapunovShapeKey& key = keys[k];
    if (key.direction.empty()) continue;
    const Eigen::VectorXd d = Eigen::Map<const Eigen::VectorXd>(key.direction.data(), static_cast<Eigen::Index>(key.direction.size()));
    // (Within rounding: normalising a unit vector again may move its last bits.)
    const std::vector<double> canonical = shape_direction(d);
    bool same = canonical.size() == key.direction.size();
    for (std::size_t i = 0; same && i < canonical.size(); ++i) same = std::abs(canonical[i] - key.direction[i]) <= 1e-12;
    if (!same || !(std::abs(d.norm() - 1.0) <= 1e-9))
      refuse(join(indexed("lyapunov.keys", k), "direction"), "must be a unit vector whose first non-zero entry is positive");
  }
  auto keyed = [&](const Eigen::VectorXd& beta, const std::string& field) {
    for (int b = 0; b < 2; ++b)
      if (tables.front().key_of(b, shape_direction(block_part(beta, b, size))) < 0)
        refuse(field, "its block " + std::to_string(b + 1) + " has no shape in lyapunov.keys");
  };
  for (std::size_t i = 0; i < a.constraints.size(); ++i) keyed(a.constraints[i].beta, indexed("constraints", i) + ".beta");
  for (std::size_t i = 0; i < a.edges.size(); ++i) keyed(a.edges[i].beta, indexed("edges", i) + ".beta");
  // A torque row takes its P from the nodes for its design normal (TorqueConstraintSet).
  for (std::size_t i = 0; i < a.torque_constraints.size(); ++i) {
    const TorqueConstraint& t = a.torque_constraints[i];
    keyed(design_torque_normal(a, t.input, t.sign), indexed("torque_constraints", i));
  }
  const bool table = a.lyapunov_scheme == LyapunovScheme::pitch_table;
  for (std::size_t c = 0; c < tables.size(); ++c) {
    const LyapunovTable& t = tables[c];
    const LoadCase& lc = a.load_cases[c];
    const std::string path = indexed("lyapunov.load_cases", c);
    if (t.nodes.empty()) refuse(join(path, "nodes"), "must not be empty");
    if (!table && (t.nodes.size() != 1 || t.nodes.front().pitch != a.design_pitch))
      refuse(join(path, "nodes"), "lyapunov.scheme design_pitch: must be one node, at controller.design_pitch");
    if (!table && !t.uncertified.empty()) refuse(join(path, "uncertified"), "lyapunov.scheme design_pitch: must be empty");
    auto uncertified = [&](double lo, double hi) {
      for (const UncertifiedPitch& u : t.uncertified)
        if (u.pitch[0] <= lo + 1e-9 && hi <= u.pitch[1] + 1e-9) return true;
      return false;
    };
    std::vector<Controller> controllers;
    for (const double m : a.load_case_loop_payloads(c)) controllers.push_back(a.load_case_loop(c, m));
    for (std::size_t i = 0; i < t.nodes.size(); ++i) {
      const LyapunovNode& n = t.nodes[i];
      const std::string np = indexed(join(path, "nodes"), i);
      if (!std::isfinite(n.pitch) || !within(n.pitch, a.limits.theta3_min, a.limits.theta3_max))
        refuse(join(np, "pitch"), "must lie inside the pitch limits");
      positive(n.decay_rate, join(np, "decay_rate"));
      if (!(n.certified[0] <= n.pitch && n.pitch <= n.certified[1])) refuse(join(np, "certified"), "must contain the node's pitch");
      if (!(n.serves[0] <= n.serves[1]) || (i > 0 && n.serves[0] != t.nodes[i - 1].serves[1]) || (i > 0 && !(n.pitch > t.nodes[i - 1].pitch)))
        refuse(join(np, "serves"), "the nodes must be in increasing pitch and serve adjoining intervals");
      // Over the pitch range: where the case's loop is certified, the node serves only what it certifies.
      if (table)
        for (const auto& r : lc.certified_pitch) {
          const double lo = std::max(n.serves[0], r[0]), hi = std::min(n.serves[1], r[1]);
          if (!(lo < hi)) continue;
          if ((lo < n.certified[0] - 1e-12 && !uncertified(lo, std::min(hi, n.certified[0]))) ||
              (hi > n.certified[1] + 1e-12 && !uncertified(std::max(lo, n.certified[1]), hi)))
            refuse(join(np, "serves"), "reaches where the loop is certified but its shapes are not");
        }
      if (n.Q.size() != keys.size()) refuse(join(np, "Q"), "must have one matrix per key");
      std::vector<Eigen::MatrixXd> loops;
      for (const Controller& controller : controllers)
        for (const double theta3v : {n.certified[0], n.pitch, n.certified[1]}) loops.push_back(loop(controller, theta3v));
      for (std::size_t k = 0; k < n.Q.size(); ++k) {
        const Eigen::MatrixXd& Q = n.Q[k];
        const std::string qp = indexed(join(np, "Q"), k);
        if (!((Q - Q.transpose()).cwiseAbs().maxCoeff() <= 1e-9 * Q.cwiseAbs().maxCoeff()) || Eigen::LLT<Eigen::MatrixXd>(Q).info() != Eigen::Success)
          refuse(qp, "must be symmetric positive definite");
        if (!(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(Q, Eigen::EigenvaluesOnly).eigenvalues().maxCoeff() <= a.q_max * (1.0 + 1e-6)))
          refuse(qp, "exceeds q_max I (lyapunov.q_max)");
        const std::vector<double>& direction = keys[k].direction;
        if (!direction.empty()) {
          const Eigen::VectorXd d = Eigen::Map<const Eigen::VectorXd>(direction.data(), size);
          if (!(d.dot(Q * d) <= 1.0 + 1e-6)) refuse(qp, "exceeds its direction's bound, e^T Q e <= 1");
        }
        for (const Eigen::MatrixXd& L : loops)
          if (!(decrease(L, keys[k].block, Q) < 0.0))
            refuse(qp, "does not certify a decrease of the case's loop over the node's certified interval");
      }
    }
    for (std::size_t i = 0; i < t.uncertified.size(); ++i)
      if (!(t.uncertified[i].pitch[0] <= t.uncertified[i].pitch[1]))
        refuse(indexed(join(path, "uncertified"), i), "must be an increasing range");
  }
}

}  // namespace boomgov
