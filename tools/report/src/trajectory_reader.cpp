#include "boomgov/report/trajectory_reader.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <string_view>

namespace boomgov::report {
namespace {

[[noreturn]] void fail(const std::string& source, std::size_t line, const std::string& column, const std::string& problem) {
  throw TrajectoryFormatError(source + ":" + std::to_string(line) + ": " + column + ": " + problem);
}

// Splits one line on commas (no quoting: the writer never quotes).
void split(std::string_view line, std::vector<std::string_view>& cells) {
  cells.clear();
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    if (comma == std::string_view::npos) {
      cells.push_back(line.substr(start));
      return;
    }
    cells.push_back(line.substr(start, comma - start));
    start = comma + 1;
  }
}

std::string printable(std::string_view cell) {
  std::string out;
  for (const char c : cell.substr(0, 24)) out += (c >= 32 && c < 127) ? c : '?';
  return out + (cell.size() > 24 ? "..." : "");
}

}  // namespace

TrajectoryTable parse_trajectory_csv(const std::string& text, const std::string& source) {
  constexpr std::array<const char*, 10> kNames{"t", "theta1", "theta2", "theta3", "theta4", "load_x", "load_y", "load_z", "u3", "u4"};
  std::array<long, kNames.size()> column{};
  column.fill(-1);
  std::vector<std::string_view> cells;
  std::size_t pos = 0, line_number = 0, header_cells = 0;
  TrajectoryTable table;
  const std::string_view all(text);
  while (pos < all.size()) {
    std::size_t end = all.find('\n', pos);
    if (end == std::string_view::npos) end = all.size();
    const std::string_view line = all.substr(pos, end - pos);
    pos = end + 1;
    ++line_number;
    if (line_number == 1) {
      split(line, cells);
      header_cells = cells.size();
      for (std::size_t c = 0; c < cells.size(); ++c)
        for (std::size_t k = 0; k < kNames.size(); ++k)
          if (cells[c] == kNames[k]) {
            if (column[k] >= 0) fail(source, 1, kNames[k], "column given twice");
            column[k] = static_cast<long>(c);
          }
      for (std::size_t k = 0; k < 5; ++k)
        if (column[k] < 0) fail(source, 1, kNames[k], "missing column (a trajectory.csv from 'boomgov run' has it)");
      const int loads = (column[5] >= 0) + (column[6] >= 0) + (column[7] >= 0);
      if (loads != 0 && loads != 3) fail(source, 1, "load_x/load_y/load_z", "give all three columns or none");
      table.has_recorded_load = loads == 3;
      const int torques = (column[8] >= 0) + (column[9] >= 0);
      if (torques == 1) fail(source, 1, "u3/u4", "give both columns or none");
      table.has_torque = torques == 2;
      continue;
    }
    if (line.empty() || line == "\r") continue;
    split(line, cells);
    if (cells.size() != header_cells)
      fail(source, line_number, "(row)", "has " + std::to_string(cells.size()) + " cells, the header " + std::to_string(header_cells));
    std::array<double, kNames.size()> value{};
    for (std::size_t k = 0; k < kNames.size(); ++k) {
      if (column[k] < 0) continue;
      const std::string_view cell = cells[static_cast<std::size_t>(column[k])];
      const char* first = cell.data();
      const char* last = cell.data() + cell.size();
      while (first < last && *first == ' ') ++first;
      const auto [ptr, ec] = std::from_chars(first, last, value[k]);
      if (ec != std::errc() || ptr != last || first == last)
        fail(source, line_number, kNames[k], "not a number: '" + printable(cell) + "'");
      if (!std::isfinite(value[k])) fail(source, line_number, kNames[k], "not finite: '" + printable(cell) + "'");
    }
    if (!table.rows.empty() && !(value[0] > table.rows.back().time))
      fail(source, line_number, "t", "must increase from row to row");
    if (value[1] * value[1] + value[2] * value[2] >= 1.0)
      fail(source, line_number, "theta1/theta2", "swing outside the pendulum's domain (theta1^2 + theta2^2 >= 1)");
    TrajectoryRow row;
    row.time = value[0];
    row.q = Vector4(value[1], value[2], value[3], value[4]);
    row.recorded_load = Vector3(value[5], value[6], value[7]);
    row.u = Vector2(value[8], value[9]);
    table.rows.push_back(row);
  }
  if (line_number == 0) fail(source, 1, "(header)", "empty file");
  if (table.rows.empty()) fail(source, line_number, "(rows)", "no samples after the header");
  return table;
}

}  // namespace boomgov::report
