#include "boomgov/runtime/artifact_fields.hpp"

#include "boomgov/runtime/units.hpp"

namespace boomgov::artifact_fields {

std::string join(const std::string& path, const std::string& key) { return path.empty() ? key : path + "." + key; }

const json& at(const json& j, const std::string& key, const std::string& path) {
  if (!j.is_object()) throw FieldError{path, "must be an object"};
  const auto it = j.find(key);
  if (it == j.end()) throw FieldError{join(path, key), "missing"};
  return *it;
}

double number(const json& j, const std::string& path) {
  if (!j.is_number()) throw FieldError{path, "must be a number"};
  const double v = j.get<double>();
  if (!std::isfinite(v)) throw FieldError{path, "must be finite"};
  return v;
}

double number(const json& j, const std::string& key, const std::string& path) { return number(at(j, key, path), join(path, key)); }

int whole(const json& j, const std::string& key, const std::string& path, double lo, double hi) {
  const double v = number(j, key, path);
  if (v != std::floor(v) || v < lo || v > hi)
    throw FieldError{join(path, key), "must be a whole number in [" + std::to_string(static_cast<long long>(lo)) + ", " +
                                          std::to_string(static_cast<long long>(hi)) + "]"};
  return static_cast<int>(v);
}

std::string text(const json& j, const std::string& key, const std::string& path) {
  const json& v = at(j, key, path);
  if (!v.is_string()) throw FieldError{join(path, key), "must be a string"};
  return v.get<std::string>();
}

const json& array(const json& j, const std::string& key, const std::string& path) {
  const json& v = at(j, key, path);
  if (!v.is_array()) throw FieldError{join(path, key), "must be a list"};
  return v;
}

bool boolean(const json& j, const std::string& key, const std::string& path) {
  const json& v = at(j, key, path);
  if (!v.is_boolean()) throw FieldError{join(path, key), "must be true or false"};
  return v.get<bool>();
}

void refuse(const std::string& field, const std::string& problem) { throw FieldError{field, problem}; }
void positive(double v, const std::string& field) {
  if (!(v > 0.0)) refuse(field, "must be positive, got " + number_text(v));
}
void nonnegative(double v, const std::string& field) {
  if (v < 0.0) refuse(field, "must not be negative, got " + number_text(v));
}
bool within(double v, double lo, double hi) { return v >= lo - 1e-9 && v <= hi + 1e-9; }
std::string indexed(const std::string& list, std::size_t i) { return list + "[" + std::to_string(i) + "]"; }

}  // namespace boomgov::artifact_fields
