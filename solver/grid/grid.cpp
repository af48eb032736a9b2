#include "grid/grid.hpp"

#include <algorithm>
#include <stdexcept>

namespace inchm {

Grid::Grid(double x_min, double y_min, double h, int cells_x, int cells_y, int fields)
    : x_min_(x_min), y_min_(y_min), h_(h), cells_x_(cells_x), cells_y_(cells_y) {
  window_ = {0, whole_columns() - 1, 0, whole_rows() - 1};
  active_.reserve(kMaxFields);  // at most one range per field: set_active never allocates
  set_fields(fields);
}

void Grid::set_fields(int fields) {
  // The scene allows at most 64 bodies and fields ([contact], max_fields); stages keep their
  // per-field scratch in arrays of this size.
  if (fields < 1 || fields > kMaxFields) throw std::logic_error("Grid: fields must be 1 to 64");
  fields_ = fields;
  allocate();
}

void Grid::set_window(const NodeBox& box) {
  if (box.empty() || box.c0 < 0 || box.r0 < 0 || box.c1 >= whole_columns() || box.r1 >= whole_rows())
    throw std::logic_error("Grid::set_window: the window must be a box inside the grid");
  window_ = box;
  allocate();
}

void Grid::allocate() {
  column_offset_ = kGhost - window_.c0;
  row_offset_ = kGhost - window_.r0;
  const std::size_t n = node_count(), layer = layer_size();
  // A window that shrank (the blocks moved) gives its memory back.
  auto fresh = [](auto& f, std::size_t size) {
    f.assign(size, {});
    if (f.capacity() > 2 * size) f.shrink_to_fit();
  };
  for (auto* f : {&mass, &velocity_x, &velocity_y, &force_x, &force_y, &half_x, &half_y, &delta_x, &delta_y})
    fresh(*f, n);
  fresh(held, n);
  if (fields_ > 1) {
    for (auto* f : {&mass_gradient_x, &mass_gradient_y, &contact_heat, &contact_front}) fresh(*f, n);
    for (auto* f : {&contact_normal_x, &contact_normal_y, &contact_mass}) fresh(*f, layer);
    fresh(contact_ref, layer);
    fresh(contact_touching, layer);
  }
  active_.assign(1, NodeRange{0, n});
}

void Grid::set_active(std::span<const NodeRange> ranges) {
  // Zero [a, b) wherever it is not in the new ranges (both lists are sorted and disjoint).
  auto zero = [&](std::size_t a, std::size_t b) {
    for (auto* f : {&mass, &velocity_x, &velocity_y, &force_x, &force_y, &half_x, &half_y, &delta_x, &delta_y,
                    &mass_gradient_x, &mass_gradient_y, &contact_heat, &contact_front})
      if (!f->empty())
        std::fill(f->begin() + static_cast<std::ptrdiff_t>(a), f->begin() + static_cast<std::ptrdiff_t>(b), 0.0);
    std::fill(held.begin() + static_cast<std::ptrdiff_t>(a), held.begin() + static_cast<std::ptrdiff_t>(b), 0);
  };
  for (const auto& old : active_) {
    std::size_t at = old.begin;
    for (const auto& r : ranges) {
      if (r.end <= at) continue;
      if (r.begin >= old.end) break;
      if (r.begin > at) zero(at, r.begin);
      at = std::max(at, r.end);
      if (at >= old.end) break;
    }
    if (at < old.end) zero(at, old.end);
  }
  active_.assign(ranges.begin(), ranges.end());
}

}  // namespace inchm
