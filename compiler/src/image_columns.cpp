#include "image_columns.hpp"

#include <array>

namespace boomgov {

std::vector<Chain> cell_chains(const ImageGeometry& image, long first_column, long last_column,
                               double column_width, std::size_t obstacle) {
  std::vector<Chain> done;
  std::vector<Chain> open;  // chains that reached the previous column, in cell order
  for (long k = first_column; k <= last_column; ++k) {
    const PitchSet set = column_cell(image, static_cast<double>(k) * column_width,
                                     static_cast<double>(k + 1) * column_width);
    std::array<int, 2> cell_links{0, 0}, chain_links{0, 0};
    std::array<int, 2> partner{-1, -1};  // for each open chain, the overlapping cell
    for (std::size_t c = 0; c < open.size(); ++c) {
      const Cell& last = open[c].back();
      for (int i = 0; i < set.count; ++i) {
        if (!overlaps(last.lo, last.hi, set.interval[i].lo, set.interval[i].hi)) continue;
        ++chain_links[c];
        ++cell_links[static_cast<std::size_t>(i)];
        partner[c] = i;
      }
    }
    std::vector<Chain> next;
    std::array<bool, 2> taken{false, false};
    for (std::size_t c = 0; c < open.size(); ++c) {
      const int i = partner[c];
      if (chain_links[c] == 1 && cell_links[static_cast<std::size_t>(i)] == 1) {
        open[c].push_back({k, set.interval[static_cast<std::size_t>(i)].lo,
                           set.interval[static_cast<std::size_t>(i)].hi, obstacle});
        taken[static_cast<std::size_t>(i)] = true;
        next.push_back(std::move(open[c]));
      } else {
        done.push_back(std::move(open[c]));
      }
    }
    for (int i = 0; i < set.count; ++i)
      if (!taken[static_cast<std::size_t>(i)])
        next.push_back({Cell{k, set.interval[static_cast<std::size_t>(i)].lo,
                             set.interval[static_cast<std::size_t>(i)].hi, obstacle}});
    open = std::move(next);
  }
  for (Chain& chain : open) done.push_back(std::move(chain));
  return done;
}

}  // namespace boomgov
