#pragma once
// Typed reading of an artifact's JSON fields, each with its dotted path for the one-line error
// ("<file>: <field>: <problem>", docs/api.md "Errors"). The runtime's artifact reader and the
// simulator's (boomgov/simulation/compiled_site.hpp) read with these; a FieldError they throw is
// caught by that reader's parse function and never crosses a public function.

#include <cmath>
#include <string>

#include <nlohmann/json.hpp>

#include "boomgov/runtime/crane_model.hpp"

namespace boomgov {

struct FieldError {
  std::string field, problem;
};

namespace artifact_fields {

using nlohmann::json;

std::string join(const std::string& path, const std::string& key);
const json& at(const json& j, const std::string& key, const std::string& path);
double number(const json& j, const std::string& path);
double number(const json& j, const std::string& key, const std::string& path);
// A whole number in [lo, hi], checked before the cast (a cast of 1e300 to int is undefined).
int whole(const json& j, const std::string& key, const std::string& path, double lo, double hi);
std::string text(const json& j, const std::string& key, const std::string& path);
const json& array(const json& j, const std::string& key, const std::string& path);
bool boolean(const json& j, const std::string& key, const std::string& path);

// Semantic checks of what was read (throw FieldError): "must be positive, got 0", ...
[[noreturn]] void refuse(const std::string& field, const std::string& problem);
void positive(double v, const std::string& field);
void nonnegative(double v, const std::string& field);
bool within(double v, double lo, double hi);  // to 1e-9: what the compiler wrote from the same limits
std::string indexed(const std::string& list, std::size_t i);  // "scenarios[2]"

template <int R, int C>
Eigen::Matrix<double, R, C> matrix(const json& j, const std::string& path) {
  if (!j.is_array() || j.size() != static_cast<std::size_t>(R)) throw FieldError{path, "must have " + std::to_string(R) + " rows"};
  Eigen::Matrix<double, R, C> M;
  for (int r = 0; r < R; ++r) {
    const json& row = j[static_cast<std::size_t>(r)];
    if (!row.is_array() || row.size() != static_cast<std::size_t>(C))
      throw FieldError{path, "row " + std::to_string(r) + " must have " + std::to_string(C) + " entries"};
    for (int c = 0; c < C; ++c) M(r, c) = number(row[static_cast<std::size_t>(c)], path);
  }
  return M;
}
template <int N>
Eigen::Matrix<double, N, 1> vector(const json& j, const std::string& path) {
  if (!j.is_array() || j.size() != static_cast<std::size_t>(N)) throw FieldError{path, "must have " + std::to_string(N) + " entries"};
  Eigen::Matrix<double, N, 1> v;
  for (int i = 0; i < N; ++i) v(i) = number(j[static_cast<std::size_t>(i)], path);
  return v;
}

// Writing: a matrix as a list of rows, a vector as a list.
template <int R, int C>
json matrix_json(const Eigen::Matrix<double, R, C>& M) {
  json rows = json::array();
  for (int r = 0; r < R; ++r) {
    json row = json::array();
    for (int c = 0; c < C; ++c) row.push_back(M(r, c));
    rows.push_back(row);
  }
  return rows;
}
template <int N>
json vector_json(const Eigen::Matrix<double, N, 1>& v) {
  json out = json::array();
  for (int i = 0; i < N; ++i) out.push_back(v(i));
  return out;
}

}  // namespace artifact_fields
}  // namespace boomgov
