#include "grid/grid.hpp"

namespace inchm {

Grid::Grid(double x_min, double y_min, double h, int cells_x, int cells_y, int fields)
    : x_min_(x_min), y_min_(y_min), h_(h), cells_x_(cells_x), cells_y_(cells_y), fields_(fields) {
  const std::size_t n = node_count();
  for (auto* f : {&mass, &velocity_x, &velocity_y, &force_x, &force_y, &half_x, &half_y, &delta_x, &delta_y})
    f->assign(n, 0.0);
  held.assign(n, 0);
  if (fields_ > 1) {
    for (auto* f : {&mass_gradient_x, &mass_gradient_y, &contact_heat, &contact_front}) f->assign(n, 0.0);
    for (auto* f : {&contact_normal_x, &contact_normal_y}) f->assign(layer_size(), 0.0);
    contact_ref.assign(layer_size(), 0);
    contact_mass.assign(layer_size(), 0.0);
    contact_touching.assign(layer_size(), 0);
  }
}

}  // namespace inchm
