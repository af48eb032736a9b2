#include "grid/node_windows.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>

#include "core/communicator.hpp"

namespace inchm {

NodeBox NodeBox::meet(const NodeBox& o) const {
  return {std::max(c0, o.c0), std::min(c1, o.c1), std::max(r0, o.r0), std::min(r1, o.r1)};
}

NodeBox NodeBox::grown(int m, int columns, int rows) const {
  if (empty()) return *this;
  return {std::max(c0 - m, 0), std::min(c1 + m, columns - 1), std::max(r0 - m, 0), std::min(r1 + m, rows - 1)};
}

NodeBox NodeBox::join(const NodeBox& o) const {
  if (empty()) return o;
  if (o.empty()) return *this;
  return {std::min(c0, o.c0), std::max(c1, o.c1), std::min(r0, o.r0), std::max(r1, o.r1)};
}

void NodeWindows::update(const Communicator& comm, std::span<const NodeBox> mine, int columns, int rows,
                         const NodeBox& window) {
  window_ = window;
  ranks_ = comm.size();
  rank_ = comm.rank();
  fields_ = static_cast<int>(mine.size());
  columns_ = columns;
  rows_ = rows;
  std::vector<std::int32_t> flat;
  flat.reserve(4 * mine.size());
  for (const auto& b : mine) flat.insert(flat.end(), {b.c0, b.c1, b.r0, b.r1});
  const std::vector<std::int32_t> all = comm.all_gather(std::span<const std::int32_t>(flat));
  touched_.resize(all.size() / 4);
  for (std::size_t k = 0; k < touched_.size(); ++k)
    touched_[k] = {all[4 * k], all[4 * k + 1], all[4 * k + 2], all[4 * k + 3]};
  reach_.assign(static_cast<std::size_t>(ranks_), NodeBox{});
  need_.resize(static_cast<std::size_t>(ranks_));
  for (int q = 0; q < ranks_; ++q) {
    for (int f = 0; f < fields_; ++f)
      reach_[static_cast<std::size_t>(q)] = reach_[static_cast<std::size_t>(q)].join(touched(q, f));
    need_[static_cast<std::size_t>(q)] = reach_[static_cast<std::size_t>(q)].grown(kMargin, columns_, rows_);
  }
  const NodeBox& need_box = need_[static_cast<std::size_t>(rank_)];
  if (!need_box.empty() && need_box.meet(window_).size() != need_box.size())
    throw std::logic_error("NodeWindows::update: this rank's grid window does not hold the nodes it needs");
}

NodeBox NodeWindows::reached(int field) const {
  NodeBox box;
  for (int q = 0; q < ranks_; ++q) box = box.join(touched(q, field).meet(need(rank_)));
  return box;
}

bool NodeWindows::books(std::size_t index) const {
  const auto stored_columns = static_cast<std::size_t>(window_.c1 - window_.c0 + 1);
  const std::size_t in_layer = index % (stored_columns * static_cast<std::size_t>(window_.r1 - window_.r0 + 1));
  const int c = static_cast<int>(in_layer % stored_columns) + window_.c0;
  const int r = static_cast<int>(in_layer / stored_columns) + window_.r0;
  for (int q = 0; q < ranks_; ++q)
    if (reach(q).holds(c, r)) return q == rank_;
  return false;  // no rank's particles reach it: nothing to count
}

void NodeWindows::combine(const Communicator& comm, double* const* targets, int count, bool maximum,
                          std::vector<double>& buffer) const {
  // locate_particles sets the windows every step, before any scatter.
  if (!ready()) throw std::logic_error("NodeWindows::combine: a node sum across ranks before locate_particles");
  std::vector<double>& result = result_;
  // Node (c, r) of field f in this rank's window.
  const auto stored_columns = static_cast<std::size_t>(window_.c1 - window_.c0 + 1);
  const std::size_t layer = stored_columns * static_cast<std::size_t>(window_.r1 - window_.r0 + 1);
  auto at = [&](int f, int c, int r) {
    return static_cast<std::size_t>(f) * layer + static_cast<std::size_t>(r - window_.r0) * stored_columns +
           static_cast<std::size_t>(c - window_.c0);
  };
  // This rank's partials on what every other rank needs, arrays then fields then rows.
  std::vector<std::vector<double>> send(static_cast<std::size_t>(ranks_));
  for (int q = 0; q < ranks_; ++q) {
    if (q == rank_) continue;
    auto& out = send[static_cast<std::size_t>(q)];
    for (int t = 0; t < count; ++t)
      for (int f = 0; f < fields_; ++f) {
        const NodeBox s = touched(rank_, f).meet(need(q));
        for (int r = s.r0; r <= s.r1; ++r)
          for (int c = s.c0; c <= s.c1; ++c) out.push_back(targets[t][at(f, c, r)]);
      }
  }
  buffer = comm.exchange(send);
  // Only nodes another rank reached need completing: per field, the box over every other
  // rank's touched nodes inside this rank's need box. There every rank's partials are added in
  // rank order; elsewhere the node holds this rank's own sum already, or zero (nobody reached it).
  const NodeBox need_box = need(rank_);
  std::vector<NodeBox>& others = others_;
  others.assign(static_cast<std::size_t>(fields_), NodeBox{});
  std::size_t total = 0;
  for (int f = 0; f < fields_; ++f) {
    for (int q = 0; q < ranks_; ++q)
      if (q != rank_)
        others[static_cast<std::size_t>(f)] = others[static_cast<std::size_t>(f)].join(touched(q, f).meet(need_box));
    total += static_cast<std::size_t>(others[static_cast<std::size_t>(f)].size());
  }
  std::vector<std::size_t>& start = start_;
  start.assign(static_cast<std::size_t>(fields_) + 1, 0);
  for (int f = 0; f < fields_; ++f)
    start[static_cast<std::size_t>(f) + 1] =
        start[static_cast<std::size_t>(f)] + static_cast<std::size_t>(others[static_cast<std::size_t>(f)].size());
  const double none = maximum ? -std::numeric_limits<double>::infinity() : 0.0;
  result.assign(total * static_cast<std::size_t>(count), none);
  auto slot = [&](int t, int f, int c, int r) {
    const NodeBox& u = others[static_cast<std::size_t>(f)];
    return static_cast<std::size_t>(t) * total + start[static_cast<std::size_t>(f)] +
           static_cast<std::size_t>(r - u.r0) * static_cast<std::size_t>(u.c1 - u.c0 + 1) +
           static_cast<std::size_t>(c - u.c0);
  };
  std::size_t from = 0;
  for (int q = 0; q < ranks_; ++q)
    for (int t = 0; t < count; ++t)
      for (int f = 0; f < fields_; ++f) {
        const NodeBox& u = others[static_cast<std::size_t>(f)];
        // Another rank's message covers its touched nodes in the need box (inside u); this
        // rank's own partials count where they fall inside u.
        const NodeBox s = q == rank_ ? touched(q, f).meet(u) : touched(q, f).meet(need_box);
        for (int r = s.r0; r <= s.r1; ++r)
          for (int c = s.c0; c <= s.c1; ++c) {
            const double v = q == rank_ ? targets[t][at(f, c, r)] : buffer[from++];
            double& x = result[slot(t, f, c, r)];
            x = maximum ? std::max(x, v) : x + v;
          }
      }
  for (int t = 0; t < count; ++t)
    for (int f = 0; f < fields_; ++f) {
      const NodeBox& u = others[static_cast<std::size_t>(f)];
      for (int r = u.r0; r <= u.r1; ++r)
        for (int c = u.c0; c <= u.c1; ++c) {
          const double v = result[slot(t, f, c, r)];
          if (maximum && v == none) continue;
          targets[t][at(f, c, r)] = v;
        }
    }
}

}  // namespace inchm
