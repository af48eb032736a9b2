#include "shape/shape_functions.hpp"

namespace inchm {

void ShapeCache::resize(std::size_t n) {
  first_i.resize(n);
  first_j.resize(n);
  count_i.resize(n);
  count_j.resize(n);
  for (auto* v : {&wx, &dwx, &wy, &dwy, &wy_area}) v->resize(n * kMaxNodes1d);
}

}  // namespace inchm
