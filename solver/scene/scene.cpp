#include "scene/scene.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <sstream>
#include <tuple>

#include "eos/eos.hpp"
#include "fracture/fracture.hpp"
#include "monitors/monitor.hpp"
#include "scene/registry.hpp"
#include "scene/scene_specs.hpp"
#include "sources/body_force.hpp"
#include "strength/strength.hpp"

namespace inchm::scene {
namespace {

/// Where a TOML node was read (a --set value names the command line).
SourceLocation where_of(const toml::node& node, const std::string& file) {
  return source_location(node.source(), file);
}

/// The required sub-table `path.key` (e.g. a material's [materials.eos]).
const toml::table& sub_table(const toml::table& parent, const std::string& key, const std::string& path,
                             const std::string& file) {
  const toml::node* node = parent.get(key);
  if (!node) throw InputError(where_of(parent, file), "missing sub-table '" + path + "." + key + "'");
  if (!node->is_table()) throw InputError(where_of(*node, file), "'" + path + "." + key + "' must be a table");
  return *node->as_table();
}

/// `text` as a TOML basic string ("..." with escapes).
std::string toml_string(const std::string& text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '"' || c == '\\') out += '\\', out += c;
    else if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", static_cast<unsigned>(c));
      out += buf;
    } else out += c;
  }
  return out + "\"";
}

/// Apply one `a.b.c=value` override to the TOML tree. Array elements are addressed by index
/// (bodies.0.density). The value is read as a TOML value if it parses as one, else as a string
/// (so units need no quotes: --set grid.cell=0.01cm). Every node and key it adds carries the
/// source name command_line_source(text), so an error or warning about it names the --set,
/// not a line of the scene file.
void apply_override(toml::table& root, const std::string& text) {
  const std::string source = command_line_source(text);
  const SourceLocation where{source, 0, 0};
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0) throw InputError(where, "expected --set key.path=value");
  const std::string path = text.substr(0, eq);
  const std::string value = text.substr(eq + 1);
  // "v = VALUE" parsed under the command-line source name.
  auto parse_value = [&](const std::string& toml_value) {
    return toml::parse("v = " + toml_value, std::string_view(source));
  };

  std::vector<std::string> parts;
  std::stringstream ss(path);
  for (std::string part; std::getline(ss, part, '.');) parts.push_back(part);
  if (parts.empty() || std::find(parts.begin(), parts.end(), "") != parts.end())
    throw InputError(where, "expected --set key.path=value (a key path like grid.cell)");

  toml::node* node = &root;
  for (std::size_t k = 0; k + 1 < parts.size(); ++k) {
    if (auto* tbl = node->as_table()) {
      toml::node* next = tbl->get(parts[k]);
      if (!next) {
        toml::table made = parse_value("{}");
        toml::node& empty = *made.get("v");
        tbl->insert(toml::key(parts[k], toml::source_region(empty.source())), std::move(*empty.as_table()));
        next = tbl->get(parts[k]);
      }
      node = next;
    } else if (auto* arr = node->as_array()) {
      char* end = nullptr;
      const long index = std::strtol(parts[k].c_str(), &end, 10);
      if (*end || index < 0 || static_cast<std::size_t>(index) >= arr->size())
        throw InputError(where, "'" + parts[k] + "' is not an index of the array before it (it has " +
                                    std::to_string(arr->size()) + " elements)");
      node = arr->get(static_cast<std::size_t>(index));
    } else {
      throw InputError(where, "'" + parts[k] + "' is not a table");
    }
  }
  auto* tbl = node->as_table();
  if (!tbl) throw InputError(where, "the parent of '" + parts.back() + "' is not a table");

  toml::table parsed;
  try {
    parsed = parse_value(value);
  } catch (const toml::parse_error&) {
    parsed = parse_value(toml_string(value));  // not a TOML value: the text itself ("0.01cm")
  }
  toml::node& v = *parsed.get("v");
  // Moved, not copied: a copied toml++ node loses its source.
  v.visit(
      [&](auto&& n) { tbl->insert_or_assign(toml::key(parts.back(), toml::source_region(n.source())), std::move(n)); });
}

/// The key table of a shape, from its `type`.
const BlockSpec& shape_spec(const toml::table& t, const std::string& file, const std::string& path) {
  const toml::node* type_node = t.get("type");
  if (!type_node || !type_node->is_string())
    throw InputError(where_of(t, file), "'" + path + ".type' is required: \"rectangle\", \"disc\" or \"polygon\"");
  const std::string type = type_node->as_string()->get();
  if (type == "rectangle") return specs::rectangle();
  if (type == "disc") return specs::disc();
  if (type == "polygon") return specs::polygon();
  throw InputError(where_of(*type_node, file),
                   "'" + path + ".type' must be \"rectangle\", \"disc\" or \"polygon\", got \"" + type + "\"");
}

/// A shape's parameters (Region::params), checked where they relate to each other.
std::vector<double> region_params(const std::string& type, const Block& block) {
  if (type == "rectangle") {
    std::vector<double> p{block.real("x_min"), block.real("x_max"), block.real("y_min"), block.real("y_max")};
    if (!(p[1] > p[0]) || !(p[3] > p[2]))
      block.fail("x_max", "the rectangle must have x_max > x_min and y_max > y_min");
    return p;
  }
  if (type == "disc") {
    const auto& c = block.reals("centre");
    if (c.size() != 2) block.fail("centre", "expected [x, y]");
    if (!(block.real("radius") > block.real("inner_radius"))) block.fail("radius", "must be greater than inner_radius");
    return {c[0], c[1], block.real("radius"), block.real("inner_radius")};
  }
  const auto& p = block.reals("points");
  if (p.size() < 6 || p.size() % 2) block.fail("points", "expected x0, y0, x1, y1, ... with at least 3 vertices");
  return p;
}

/// A [bodies.shape] table and, recursively, its [[...subtract]] tables; each table's Block is
/// appended to `blocks` (parent before its subtractions, for the effective scene).
Region read_region(const toml::table& t, const std::string& file, const std::string& path, std::vector<Block>& blocks) {
  Block block = read_block(t, shape_spec(t, file, path), file, path, {"subtract"});
  Region r;
  r.type = block.text("type");
  r.params = region_params(r.type, block);
  blocks.push_back(std::move(block));
  if (const toml::node* sub = t.get("subtract")) {
    const auto* arr = sub->as_array();
    if (!arr)
      throw InputError(where_of(*sub, file), "'" + path + ".subtract' must be an array of tables [[...subtract]]");
    for (std::size_t k = 0; k < arr->size(); ++k) {
      const auto* st = arr->get(k)->as_table();
      if (!st) throw InputError(where_of(*arr->get(k), file), "'" + path + ".subtract' entries must be tables");
      r.subtract.push_back(read_region(*st, file, path + ".subtract." + std::to_string(k), blocks));
    }
  }
  return r;
}

/// The kind named by a [boundaries] side value (a declared choice, so one of these).
BoundaryKind boundary_kind(const std::string& s) {
  if (s == "wall") return BoundaryKind::Wall;
  if (s == "symmetry") return BoundaryKind::Symmetry;
  if (s == "axis") return BoundaryKind::Axis;
  if (s == "outflow") return BoundaryKind::Outflow;
  return BoundaryKind::Piston;
}

/// The number of cells of size h across `extent`, which must be a whole number of them.
int whole_cells(double extent, double h, const Block& grid, const std::string& key) {
  const double n = extent / h;
  const long rounded = std::lround(n);
  // The extent and the cell together miss: blame the one a --set gave, if one did.
  if (rounded < 1 || std::abs(n - static_cast<double>(rounded)) > 1e-6 * std::max(1.0, n))
    grid.fail(on_command_line(grid.where("cell")) ? "cell" : key,
              "the extent (" + std::to_string(extent) + ") must be a whole number of cells of size " +
                  std::to_string(h) + " (got " + std::to_string(n) + ")");
  if (rounded > 100'000'000)  // 1e8 cells in one direction: far past any machine's memory in 2D
    grid.fail("cell", "gives " + std::to_string(rounded) + " cells along " + key.substr(0, 1) +
                          " (at most 1e8 in a direction): use a larger cell");
  return static_cast<int>(rounded);
}

/// Memory the machine can still give (MemAvailable of /proc/meminfo) [bytes]; 0 when unknown.
double available_memory_bytes() {
  std::ifstream in("/proc/meminfo");
  std::string key;
  double kib = 0;
  std::string unit;
  while (in >> key >> kib >> unit)
    if (key == "MemAvailable:") return kib * 1024.0;
  return 0.0;
}

/// The node arrays and the particles against the memory the machine has: a grid too fine for it is an input
/// error naming grid.cell with the numbers, not a std::bad_alloc in the middle of the set-up.
/// Per node and velocity field: 9 double arrays and a byte (every scene), 4 more doubles with
/// contact, and the scatter's per-thread buffers (up to 5 doubles per thread; 2 threads
/// counted), and the particles the bodies will seed.
void check_node_memory(const Scene& s) {
  double fields = 1.0;
  if (s.contact) {
    fields = static_cast<double>(s.bodies.size());
    if (s.contact->text("fields") == "fragments")
      fields = std::max(fields, static_cast<double>(s.contact->integer("max_fields")));
  }
  const double nodes = (s.cells_x + 1.0 + 6.0) * (s.cells_y + 1.0 + 6.0) * fields;
  const double per_node = 8.0 * (9.0 + (s.contact ? 4.0 : 0.0) + 5.0 * 2.0) + 1.0;
  // Particles: each body's box on the grid times its particles per cell (overlaps counted
  // twice, so at most a grid full at the densest layout), ~3 kB each: the EFP case's peak
  // memory less its grid at the paper's grid (395 k particles, 1.67 GB; 2.7 kB a particle with
  // the fragment search's and contact's arrays).
  constexpr double kBytesPerParticle = 3000.0;
  double particles = 0, densest = 1;
  for (const auto& b : s.bodies) {
    const auto box = b.region.bounds();
    const double w = std::max(0.0, std::min(box[1], s.x_max) - std::max(box[0], s.x_min));
    const double h = std::max(0.0, std::min(box[3], s.y_max) - std::max(box[2], s.y_min));
    const double n2 = static_cast<double>(b.particles_per_cell) * b.particles_per_cell;
    particles += (std::ceil(w / s.cell) + 1) * (std::ceil(h / s.cell) + 1) * n2;
    densest = std::max(densest, n2);
  }
  particles = std::min(particles, static_cast<double>(s.cells_x) * s.cells_y * densest);
  const double grid_bytes = nodes * per_node, particle_bytes = particles * kBytesPerParticle;
  const double need = grid_bytes + particle_bytes, have = available_memory_bytes();
  if (have > 0.0 && need > have) {
    std::ostringstream os;
    os << "the run needs about " << need / 1073741824.0 << " GiB: " << grid_bytes / 1073741824.0
       << " GiB for the grid's node arrays (" << s.cells_x << " x " << s.cells_y << " cells, " << fields
       << " velocity field(s), " << per_node << " bytes per node) and " << particle_bytes / 1073741824.0
       << " GiB for up to " << particles << " particles (~" << kBytesPerParticle / 1000 << " kB each), more than the "
       << have / 1073741824.0 << " GiB this machine has available: use a larger cell or a smaller domain";
    s.grid.fail("cell", os.str());
  }
}

}  // namespace

const char* side_name(Side s) {
  switch (s) {
    case Side::XMin:
      return "x_min";
    case Side::XMax:
      return "x_max";
    case Side::YMin:
      return "y_min";
    case Side::YMax:
      return "y_max";
  }
  return "?";
}

bool Region::contains(double x, double y) const {
  bool inside = false;
  if (type == "rectangle") {
    inside = x >= params[0] && x <= params[1] && y >= params[2] && y <= params[3];
  } else if (type == "disc") {
    const double r = std::hypot(x - params[0], y - params[1]);
    inside = r <= params[2] && r >= params[3];
  } else {
    const std::size_t n = params.size() / 2;
    for (std::size_t a = 0, b = n - 1; a < n; b = a++) {
      const double xa = params[2 * a], ya = params[2 * a + 1], xb = params[2 * b], yb = params[2 * b + 1];
      if ((ya > y) != (yb > y) && x < (xb - xa) * (y - ya) / (yb - ya) + xa) inside = !inside;
    }
  }
  if (!inside) return false;
  for (const auto& s : subtract)
    if (s.contains(x, y)) return false;
  return true;
}

std::array<double, 4> Region::bounds() const {
  if (type == "rectangle") return {params[0], params[1], params[2], params[3]};
  if (type == "disc")
    return {params[0] - params[2], params[0] + params[2], params[1] - params[2], params[1] + params[2]};
  std::array<double, 4> b{params[0], params[0], params[1], params[1]};
  for (std::size_t k = 0; k < params.size(); k += 2) {
    b[0] = std::min(b[0], params[k]);
    b[1] = std::max(b[1], params[k]);
    b[2] = std::min(b[2], params[k + 1]);
    b[3] = std::max(b[3], params[k + 1]);
  }
  return b;
}

namespace {

/// The scene text parsed (`file` names it in errors), with the --set overrides patched into its tree.
toml::table parse_scene_text(const std::string& text, const std::string& file,
                             const std::vector<std::string>& overrides) {
  toml::table root;
  try {
    root = toml::parse(text, std::string_view(file));
  } catch (const toml::parse_error& e) {
    const auto& src = e.source();
    throw InputError(SourceLocation{file, static_cast<int>(src.begin.line), static_cast<int>(src.begin.column)},
                     std::string("invalid TOML: ") + std::string(e.description()));
  }
  for (const auto& o : overrides) apply_override(root, o);
  return root;
}

/// Every top-level key must name a block.
void reject_unknown_blocks(const toml::table& root, const std::string& file) {
  const std::vector<std::string> known{"run",     "grid",      "numerics",   "viscosity",  "boundaries",
                                       "output",  "materials", "bodies",     "body_force", "monitors",
                                       "contact", "events",    "detonation", "mixed_cells"};
  for (const auto& [key, node] : root) {
    if (std::find(known.begin(), known.end(), std::string(key.str())) == known.end())
      throw InputError(where_of(node, file),
                       "unknown block '" + std::string(key.str()) +
                           "' (expected run, grid, numerics, viscosity, boundaries, output, materials, "
                           "bodies, body_force, monitors, contact, events, detonation, mixed_cells)");
  }
}

/// The table [name]; an empty one when it is absent and optional, so its defaults apply.
const toml::table& block_table(const toml::table& root, const std::string& name, bool required,
                               const std::string& file) {
  static const toml::table empty;
  const toml::node* n = root.get(name);
  if (!n) {
    if (required) throw InputError(SourceLocation{file, 1, 1}, "missing block [" + name + "]");
    return empty;
  }
  if (!n->is_table()) throw InputError(where_of(*n, file), "'" + name + "' must be a table [" + name + "]");
  return *n->as_table();
}

/// The entry of `registry` that `table`'s `type` names; `what` says what kind of model it is in
/// the error ("EOS type", "strength model").
template <class Entry>
const Entry& registered_type(const toml::table& table, const Registry<Entry>& registry, const std::string& type_path,
                             const std::string& what, const std::string& file) {
  const toml::node* type = table.get("type");
  if (!type || !type->is_string()) throw InputError(where_of(table, file), "'" + type_path + "' is required");
  const std::string name = type->as_string()->get();
  const Entry* entry = find_entry(registry, name);
  if (!entry)
    throw InputError(where_of(*type, file),
                     "unknown " + what + " \"" + name + "\" (known: " + registered_names(registry) + ")");
  return *entry;
}

/// [run] [grid] [numerics] [viscosity] [boundaries] [output]: the blocks of plain keys (their
/// ranges are checked as they are read).
void read_settings_blocks(Scene& s, const toml::table& root) {
  s.run = read_block(block_table(root, "run", true, s.file), specs::run(), s.file, "run");
  s.grid = read_block(block_table(root, "grid", true, s.file), specs::grid(), s.file, "grid");
  s.numerics = read_block(block_table(root, "numerics", false, s.file), specs::numerics(), s.file, "numerics");
  s.viscosity = read_block(block_table(root, "viscosity", false, s.file), specs::viscosity(), s.file, "viscosity");
  s.boundaries = read_block(block_table(root, "boundaries", false, s.file), specs::boundaries(), s.file, "boundaries");
  s.output = read_block(block_table(root, "output", false, s.file), specs::output(), s.file, "output");
  s.shape = s.numerics.text("shape") == "linear" ? ShapeKind::Linear : ShapeKind::Gimp;
}

/// A spherical grid (grid/geometry.hpp): r from r_min to r_max in cells of dr = cell, theta from
/// theta_min to theta_max in theta_cells; its logical grid is xi = r, eta = R0 theta with
/// R0 = dr / dtheta (square cells). Kept in x_min .. y_max, the logical extents.
void resolve_spherical_grid(Scene& s) {
  constexpr double kDegree = std::numbers::pi / 180.0;
  s.cell = s.grid.real("cell");
  const double r_min = s.grid.real("r_min"), r_max = s.grid.real("r_max");
  if (!s.grid.was_given("r_max")) s.grid.fail("r_max", "is required for a spherical grid");
  if (!(r_max > r_min)) s.grid.fail("r_max", "must be greater than r_min");
  const double t0 = s.grid.real("theta_min"), t1 = s.grid.real("theta_max");
  if (!(t1 > t0)) s.grid.fail("theta_max", "must be greater than theta_min");
  const long cells = s.grid.integer("theta_cells");
  if (cells < 1) s.grid.fail("theta_cells", "a spherical grid needs theta_cells >= 1");
  const double dtheta = (t1 - t0) * kDegree / static_cast<double>(cells);
  const double r0 = s.cell / dtheta;
  s.geometry = Geometry(GeometryKind::Spherical, r0);
  s.x_min = r_min;
  s.x_max = r_max;
  s.cells_x = whole_cells(r_max - r_min, s.cell, s.grid, "r_max");
  s.cells_y = static_cast<int>(cells);
  s.y_min = r0 * t0 * kDegree;
  s.y_max = s.y_min + s.cell * s.cells_y;
}

/// The grid's geometry, extents and cell counts: each extent a whole number of cells, an
/// axisymmetric grid starting at the axis.
void resolve_grid(Scene& s) {
  if (s.grid.text("geometry") == "spherical") return resolve_spherical_grid(s);
  for (const char* key : {"x_min", "x_max", "y_min", "y_max"})
    if (!s.grid.was_given(key)) s.grid.fail(key, std::string("is required for a ") + s.grid.text("geometry") + " grid");
  s.geometry = Geometry(s.grid.text("geometry") == "axisymmetric" ? GeometryKind::Axisymmetric : GeometryKind::Planar);
  s.x_min = s.grid.real("x_min");
  s.x_max = s.grid.real("x_max");
  s.y_min = s.grid.real("y_min");
  s.y_max = s.grid.real("y_max");
  s.cell = s.grid.real("cell");
  if (!(s.x_max > s.x_min)) s.grid.fail("x_max", "must be greater than x_min");
  if (!(s.y_max > s.y_min)) s.grid.fail("y_max", "must be greater than y_min");
  s.cells_x = whole_cells(s.x_max - s.x_min, s.cell, s.grid, "x_max");
  s.cells_y = whole_cells(s.y_max - s.y_min, s.cell, s.grid, "y_max");
  if (s.geometry.axisymmetric() && s.y_min != 0.0)
    s.grid.fail("y_min", "an axisymmetric grid starts at the axis: y_min = 0");
}

/// Each side's kind, piston velocity and wall friction; a velocity only on a piston, a friction
/// only on a wall, the axis only at y_min of an axisymmetric grid (which must have it).
void resolve_boundaries(Scene& s) {
  for (Side side : {Side::XMin, Side::XMax, Side::YMin, Side::YMax}) {
    const std::string key = side_name(side);
    auto& b = s.sides[static_cast<int>(side)];
    b.kind = boundary_kind(s.boundaries.text(key));
    b.velocity = s.boundaries.real(key + "_velocity");
    if (s.geometry.spherical()) {
      // theta = 0 and theta = 180 degrees lie on the axis; a side there must be the axis.
      const double theta = side == Side::YMin ? s.grid.real("theta_min") : s.grid.real("theta_max");
      const bool on_axis = (side == Side::YMin && theta == 0.0) || (side == Side::YMax && theta == 180.0);
      if ((side == Side::YMin || side == Side::YMax) && on_axis != (b.kind == BoundaryKind::Axis))
        s.boundaries.fail(key, on_axis ? "a spherical grid's side at theta = 0 or 180 degrees must be \"axis\""
                                       : "\"axis\" is only for a spherical grid's side at theta = 0 or 180 degrees");
      if ((side == Side::XMin || side == Side::XMax) && b.kind == BoundaryKind::Axis)
        s.boundaries.fail(key, "\"axis\" is only for a spherical grid's side at theta = 0 or 180 degrees");
      if (b.kind == BoundaryKind::Piston) s.boundaries.fail(key, "a spherical grid has no pistons");
      if (b.kind == BoundaryKind::Outflow && side != Side::XMax)
        s.boundaries.fail(key, "a spherical grid's outflow side is x_max (r = r_max) only");
      if (side == Side::XMin && s.x_min == 0.0 && b.kind != BoundaryKind::Wall && b.kind != BoundaryKind::Symmetry)
        s.boundaries.fail(key, "a spherical grid from r = 0 needs x_min = \"wall\" or \"symmetry\" at the centre");
    } else if (b.kind == BoundaryKind::Axis && !(side == Side::YMin && s.geometry.axisymmetric()))
      s.boundaries.fail(key, "\"axis\" is only for y_min of an axisymmetric grid");
    if (b.kind != BoundaryKind::Piston && b.velocity != 0.0)
      s.boundaries.fail(key + "_velocity", "only a piston side takes a velocity");
    b.friction = s.boundaries.real(key + "_friction");
    if (b.kind != BoundaryKind::Wall && b.friction != 0.0)
      s.boundaries.fail(key + "_friction", "only a wall side takes a friction coefficient");
  }
  if (s.geometry.axisymmetric() && !s.geometry.spherical() && s.side(Side::YMin).kind != BoundaryKind::Axis)
    s.boundaries.fail("y_min", "an axisymmetric grid needs y_min = \"axis\"");
}

/// A material's [materials.eos], optional [materials.strength] and optional [materials.fracture]:
/// their blocks, and the models built from them. Building a model validates what its keys' ranges
/// cannot (a strength model's keys against its EOS: K = rho0 c0^2, rho0; a fracture model's needs
/// of the strength model), so it happens here, once; the Simulation shares the models.
void read_material_models(Scene& s, const toml::table& material, const std::string& path) {
  const auto& eos_table = sub_table(material, "eos", path, s.file);
  const auto& eos = registered_type(eos_table, eos_registry(), path + ".eos.type", "EOS type", s.file);
  s.eos_blocks.push_back(read_block(eos_table, *eos.spec, s.file, path + ".eos"));
  MaterialModels models{eos.make(s.eos_blocks.back()), nullptr, nullptr};
  std::optional<Block> strength_block;
  if (material.get("strength")) {
    const auto& table = sub_table(material, "strength", path, s.file);
    const auto& strength =
        registered_type(table, strength_registry(), path + ".strength.type", "strength model", s.file);
    strength_block = read_block(table, *strength.spec, s.file, path + ".strength");
    models.strength = strength.make(*strength_block, *models.eos);
  }
  s.strength_blocks.push_back(std::move(strength_block));
  std::optional<Block> fracture_block;
  if (material.get("fracture")) {
    const auto& table = sub_table(material, "fracture", path, s.file);
    const auto& fracture =
        registered_type(table, fracture_registry(), path + ".fracture.type", "fracture model", s.file);
    fracture_block = read_block(table, *fracture.spec, s.file, path + ".fracture");
    models.fracture = fracture.make(*fracture_block, models.strength.get());  // some need the strength model
  }
  s.fracture_blocks.push_back(std::move(fracture_block));
  s.material_models.push_back(std::move(models));
}

/// [[materials]]: at least one, each with a unique name.
void read_materials(Scene& s, const toml::table& root) {
  const toml::node* mats = root.get("materials");
  if (!mats || !mats->is_array_of_tables())
    throw InputError(mats ? where_of(*mats, s.file) : SourceLocation{s.file, 1, 1},
                     "expected at least one [[materials]] table");
  const auto& mat_array = *mats->as_array();
  for (std::size_t k = 0; k < mat_array.size(); ++k) {
    const auto& t = *mat_array.get(k)->as_table();
    const std::string path = "materials." + std::to_string(k);
    Block mb = read_block(t, specs::material(), s.file, path, {"eos", "strength", "fracture"});
    const std::string& name = mb.text("name");
    if (std::find(s.material_names.begin(), s.material_names.end(), name) != s.material_names.end())
      mb.fail("name", "duplicate material name '" + name + "'");
    read_material_models(s, t, path);
    s.material_names.push_back(name);
    s.material_blocks.push_back(std::move(mb));
  }
}

/// How a body's internal energy is given: at most one of pressure, specific_internal_energy,
/// total_internal_energy is non-zero (zero counts as not given: effective scenes list all three).
void read_body_energy(const Block& bb, BodySetting& body) {
  int given = 0;
  for (auto [key, kind] : {std::pair{"pressure", BodySetting::EnergyGiven::Pressure},
                           std::pair{"specific_internal_energy", BodySetting::EnergyGiven::Specific},
                           std::pair{"total_internal_energy", BodySetting::EnergyGiven::Total}}) {
    if (bb.real(key) == 0.0) continue;
    ++given;
    body.energy_given = kind;
    body.energy_value = bb.real(key);
    if (given > 1)
      bb.fail(key, "give at most one non-zero value of pressure, specific_internal_energy, total_internal_energy");
  }
}

/// One [[bodies]] table (the k-th): its material, region, initial state and seeding.
BodySetting read_body(Scene& s, const toml::table& t, std::size_t k) {
  const std::string path = "bodies." + std::to_string(k);
  Block bb = read_block(t, specs::body(), s.file, path, {"shape"});
  BodySetting body;
  body.material = bb.text("material");
  auto mit = std::find(s.material_names.begin(), s.material_names.end(), body.material);
  if (mit == s.material_names.end()) bb.fail("material", "no material named '" + body.material + "'");
  body.material_index = static_cast<int>(mit - s.material_names.begin());
  body.region = read_region(sub_table(t, "shape", path, s.file), s.file, path + ".shape", s.shape_blocks);
  body.density = bb.real("density");
  read_body_energy(bb, body);
  const auto& v = bb.reals("velocity");
  if (v.size() != 2) bb.fail("velocity", "expected [u, w]");
  body.velocity_x = v[0];
  body.velocity_y = v[1];
  body.radial_velocity = bb.real("radial_velocity");
  const auto& c = bb.reals("centre");
  if (c.size() != 2) bb.fail("centre", "expected [x, y]");
  body.centre_x = c[0];
  body.centre_y = c[1];
  body.particles_per_cell = static_cast<int>(bb.integer("particles_per_cell"));
  body.perturbation = bb.real("perturbation");
  body.seed = bb.integer("seed");
  s.body_blocks.push_back(std::move(bb));
  return body;
}

/// [[bodies]]: at least one.
void read_bodies(Scene& s, const toml::table& root) {
  const toml::node* bodies = root.get("bodies");
  if (!bodies || !bodies->is_array_of_tables())
    throw InputError(bodies ? where_of(*bodies, s.file) : SourceLocation{s.file, 1, 1},
                     "expected at least one [[bodies]] table");
  const auto& body_array = *bodies->as_array();
  for (std::size_t k = 0; k < body_array.size(); ++k)
    s.bodies.push_back(read_body(s, *body_array.get(k)->as_table(), k));
}

/// The optional [body_force]: its keys depend on its type, like a shape's; checked against the
/// rest of the scene now, not at run time.
void read_body_force(Scene& s, const toml::table& root) {
  const toml::node* bf = root.get("body_force");
  if (!bf) return;
  if (!bf->is_table()) throw InputError(where_of(*bf, s.file), "'body_force' must be a table [body_force]");
  const auto& t = *bf->as_table();
  const toml::node* type = t.get("type");
  if (!type || !type->is_string())
    throw InputError(where_of(t, s.file), "'body_force.type' is required: \"gravity\" or \"manufactured_wave\"");
  s.body_force_type = type->as_string()->get();
  if (s.body_force_type != "gravity" && s.body_force_type != "manufactured_wave")
    throw InputError(where_of(*type, s.file), "'body_force.type' must be \"gravity\" or \"manufactured_wave\", got \"" +
                                                  s.body_force_type + "\"");
  s.body_force = read_block(t, s.body_force_type == "gravity" ? specs::gravity() : specs::manufactured_wave(), s.file,
                            "body_force");
  s.body_force_model = make_body_force(s);  // checked against the rest of the scene here, built once
}

/// The optional [contact]: its presence gives every body its own velocity field (2 to 64 bodies;
/// one is enough with fields = "fragments").
/// The optional [detonation]: a programmed burn of one material whose EOS is its products'.
void read_detonation(Scene& s, const toml::table& root) {
  const toml::node* dn = root.get("detonation");
  if (!dn) return;
  if (!dn->is_table()) throw InputError(where_of(*dn, s.file), "'detonation' must be a table [detonation]");
  s.detonation = read_block(*dn->as_table(), specs::detonation(), s.file, "detonation");
  const Block& b = *s.detonation;
  const auto& names = s.material_names;
  if (std::find(names.begin(), names.end(), b.text("material")) == names.end())
    b.fail("material", "no material named '" + b.text("material") + "'");
  if (b.reals("points").size() % 2 != 0) b.fail("points", "expected a flat list x0, y0, x1, y1, ... (pairs)");
  if (b.reals("segments").size() % 4 != 0)
    b.fail("segments", "expected a flat list of segments x0, y0, x1, y1, ... (four numbers each)");
  if (b.reals("points").empty() && b.reals("segments").empty())
    b.fail("points", "give the initiation: points (x, y pairs) or segments (x0, y0, x1, y1 each)");
}

/// The optional [mixed_cells]: the concentration method (M10); one velocity field only.
void read_mixed_cells(Scene& s, const toml::table& root) {
  const toml::node* mn = root.get("mixed_cells");
  if (!mn) return;
  if (!mn->is_table()) throw InputError(where_of(*mn, s.file), "'mixed_cells' must be a table [mixed_cells]");
  s.mixed_cells = read_block(*mn->as_table(), specs::mixed_cells(), s.file, "mixed_cells");
  if (s.mixed_cells->text("method") != "none" && s.contact)
    s.mixed_cells->fail("method",
                        "the concentration method needs one shared velocity field; [contact] gives every body its own "
                        "(mixed cells of one field are where the bodies share nodes: remove [contact] or set method = "
                        "\"none\")");
}

void read_contact(Scene& s, const toml::table& root) {
  const toml::node* ct = root.get("contact");
  if (!ct) return;
  if (!ct->is_table()) throw InputError(where_of(*ct, s.file), "'contact' must be a table [contact]");
  s.contact = read_block(*ct->as_table(), specs::contact(), s.file, "contact");
  // One body is enough when its fragments get the fields (a plate that spalls on its own).
  if (s.bodies.size() < 2 && s.contact->text("fields") != "fragments")
    throw InputError(where_of(*ct, s.file),
                     "[contact] needs at least two bodies (each body gets its own velocity field), or fields = "
                     "\"fragments\" (each fragment gets one)");
  if (s.bodies.size() > 64)
    throw InputError(where_of(*ct, s.file),
                     "[contact] takes at most 64 bodies (each gets its own velocity field); the scene has " +
                         std::to_string(s.bodies.size()));
}

/// The optional [[monitors]]: each table read with the keys of its type (monitor_registry()).
void read_monitors(Scene& s, const toml::table& root) {
  const toml::node* mons = root.get("monitors");
  if (!mons) return;
  if (!mons->is_array_of_tables())
    throw InputError(where_of(*mons, s.file), "'monitors' must be an array of tables [[monitors]]");
  const auto& arr = *mons->as_array();
  for (std::size_t k = 0; k < arr.size(); ++k) {
    const auto& t = *arr.get(k)->as_table();
    const std::string path = "monitors." + std::to_string(k);
    const auto& monitor = registered_type(t, monitor_registry(), path + ".type", "monitor type", s.file);
    s.monitor_blocks.push_back(read_block(t, *monitor.spec, s.file, path));
  }
}

/// The optional [[events]] (the interrupt table): each table read and checked on its own; what an
/// event may name (keys, processes) is checked when the run is built (sim/events.cpp).
void read_events(Scene& s, const toml::table& root) {
  const toml::node* events = root.get("events");
  if (!events) return;
  if (!events->is_array_of_tables())
    throw InputError(where_of(*events, s.file), "'events' must be an array of tables [[events]]");
  const auto& arr = *events->as_array();
  for (std::size_t k = 0; k < arr.size(); ++k) {
    Block b = read_block(*arr.get(k)->as_table(), specs::event(), s.file, "events." + std::to_string(k));
    if (b.was_given("time") == b.was_given("step")) b.fail("action", "an event needs exactly one of 'time' and 'step'");
    s.event_blocks.push_back(std::move(b));
  }
}

/// "x 0..10 cm, y 0..5 cm" of a box {x0, x1, y0, y1}.
std::string box_text(double x0, double x1, double y0, double y1) {
  std::ostringstream os;
  os.precision(6);
  os << "x " << x0 << ".." << x1 << " cm, y " << y0 << ".." << y1 << " cm";
  return os.str();
}

/// How a body's particle lattice meets the grid: seed_particles puts particles at
/// node_x(i) + (a + 1/2) h/n for the cells i of the grid only, so lattice points of the body
/// beyond a side are dropped. Beyond a symmetry side or the axis they are not counted: the
/// mirror image there is the part of the body the grid does not hold (a disc centred on the
/// axis). Counted without the random perturbation.
struct Coverage {
  long inside = 0;       ///< lattice points of the body inside the grid
  long dropped = 0;      ///< ... beyond a side that is not a mirror (-1: too many to count)
  bool outside = false;  ///< the body's box reaches past a side that is not a mirror
};

Coverage body_coverage(const Scene& s, const BodySetting& body) {
  const double h = s.cell;
  const int n = body.particles_per_cell;
  const double spacing = h / n;
  const auto box = body.region.bounds();
  auto mirror = [&](Side side) {
    const auto kind = s.side(side).kind;
    return kind == BoundaryKind::Symmetry || kind == BoundaryKind::Axis;
  };
  const bool mx0 = mirror(Side::XMin), mx1 = mirror(Side::XMax), my0 = mirror(Side::YMin), my1 = mirror(Side::YMax);
  // Cell ranges of the box; a box past any sensible size is clamped to a margin around the grid
  // (the points there are then not counted one by one).
  const double i_lo = std::floor((box[0] - s.x_min) / h), i_hi = std::ceil((box[1] - s.x_min) / h);
  const double j_lo = std::floor((box[2] - s.y_min) / h), j_hi = std::ceil((box[3] - s.y_min) / h);
  Coverage c;
  c.outside = (i_lo < 0 && !mx0) || (i_hi > s.cells_x && !mx1) || (j_lo < 0 && !my0) || (j_hi > s.cells_y && !my1);
  // Counted one by one only while the box's lattice is at most a few times the grid's (what
  // seeding visits anyway): a polygon with one vertex 100 grids away made the count 41 M points,
  // 1.6 s in Release and a libFuzzer timeout (22 s) under the sanitizers.
  const double points = (i_hi - i_lo) * (j_hi - j_lo) * n * n;
  const bool countable = points <= 4.0 * s.cells_x * s.cells_y * n * n + 1e5;
  auto clamp = [&](double v, int lo, int hi) { return static_cast<int>(std::clamp(v, double(lo), double(hi))); };
  const int i0 = countable ? static_cast<int>(i_lo) : clamp(i_lo, 0, s.cells_x);
  const int i1 = countable ? static_cast<int>(i_hi) : clamp(i_hi, 0, s.cells_x);
  const int j0 = countable ? static_cast<int>(j_lo) : clamp(j_lo, 0, s.cells_y);
  const int j1 = countable ? static_cast<int>(j_hi) : clamp(j_hi, 0, s.cells_y);
  for (int j = j0; j < j1; ++j)
    for (int i = i0; i < i1; ++i) {
      const bool in_grid = i >= 0 && i < s.cells_x && j >= 0 && j < s.cells_y;
      const bool beyond = (i < 0 && !mx0) || (i >= s.cells_x && !mx1) || (j < 0 && !my0) || (j >= s.cells_y && !my1);
      if (!in_grid && !beyond) continue;  // only past a mirror side: the image's part
      for (int b = 0; b < n; ++b)
        for (int a = 0; a < n; ++a) {
          // As seed_particles: Grid::node_x(i) = x_min + h i.
          const double x = (s.x_min + h * i) + (a + 0.5) * spacing;
          const double y = (s.y_min + h * j) + (b + 0.5) * spacing;
          if (!body.region.contains(x, y)) continue;
          ++(in_grid ? c.inside : c.dropped);
        }
    }
  if (!countable && c.outside) c.dropped = -1;
  return c;
}

/// A spherical grid does not run the state smoothing M7 (its domain reshape is in rectangular
/// terms; the process leaves it out there): a viscous fluid scene that would run it is told so,
/// at the key that would have switched it on.
void warn_spherical_leaves_out(Scene& s) {
  if (!s.geometry.spherical() || !has_fluid(s)) return;
  const bool viscous = s.viscosity.real("linear") > 0.0 || s.viscosity.real("quadratic") > 0.0;
  auto tell = [&](const char* key, const char* what) {
    s.warnings.push_back({s.numerics.where(key), std::string("numerics.") + key + ": " + what +
                                                     " does not run on a spherical grid (left out)"});
  };
  if (!viscous) return;
  for (const char* key : {"state_smoothing", "front_energy_smoothing"})
    if (s.numerics.real(key) > 0.0) tell(key, "the state smoothing (M7)");
}

/// Every body must put particles on the grid: one with none is an error at its [[bodies]]
/// line (wholly outside the grid, or between the particle positions); one partly outside a
/// side (not a symmetry side or the axis) is a warning with the counts.
void check_bodies_in_grid(Scene& s) {
  // A spherical grid's extents are logical (r, R0 theta): seeding says when a body has no particle.
  if (s.geometry.spherical()) return;
  const std::string grid = box_text(s.x_min, s.x_max, s.y_min, s.y_max);
  for (std::size_t k = 0; k < s.bodies.size(); ++k) {
    const auto& body = s.bodies[k];
    const Block& bb = s.body_blocks[k];
    const auto box = body.region.bounds();
    const std::string name = "body " + std::to_string(k) + " (material '" + body.material + "')";
    const std::string where_text = "grid " + grid + "; body " + box_text(box[0], box[1], box[2], box[3]);
    const Coverage c = body_coverage(s, body);
    if (c.inside == 0) {
      const bool off_grid = box[1] <= s.x_min || box[0] >= s.x_max || box[3] <= s.y_min || box[2] >= s.y_max;
      std::ostringstream why;
      why.precision(6);
      if (off_grid || c.dropped != 0) why << "is wholly outside the grid (" << where_text << ")";
      else
        why << "is smaller than a particle: no particle position falls inside its shape (" << where_text
            << "; particle spacing " << s.cell / body.particles_per_cell
            << " cm: use a finer grid.cell or more particles_per_cell)";
      throw InputError(bb.location(), name + " has no particles: it " + why.str());
    }
    if (!c.outside || c.dropped == 0) continue;
    std::string counts = c.dropped < 0 ? "particles beyond the grid dropped"
                                       : std::to_string(c.dropped) + " of " + std::to_string(c.dropped + c.inside) +
                                             " particles dropped";
    if (body.perturbation > 0) counts += " (counted before the random perturbation)";
    s.warnings.push_back({bb.location(), name + " is partly outside the grid: " + counts + " (" + where_text + ")"});
  }
}

/// The warnings of every block, in the order of the file, then those of the --set values in
/// the order given.
void collect_key_warnings(Scene& s) {
  std::vector<const Block*> blocks{&s.run, &s.grid, &s.numerics, &s.viscosity, &s.boundaries, &s.output};
  for (const auto* list :
       {&s.material_blocks, &s.eos_blocks, &s.body_blocks, &s.shape_blocks, &s.monitor_blocks, &s.event_blocks})
    for (const auto& b : *list) blocks.push_back(&b);
  for (const auto* list : {&s.strength_blocks, &s.fracture_blocks})
    for (const auto& b : *list)
      if (b) blocks.push_back(&*b);
  if (!s.body_force_type.empty()) blocks.push_back(&s.body_force);
  if (s.contact) blocks.push_back(&*s.contact);
  for (const Block* b : blocks) s.warnings.insert(s.warnings.end(), b->warnings().begin(), b->warnings().end());
}

/// File warnings by line and column, then command-line ones in the order of the --set values.
void sort_warnings(Scene& s) {
  auto rank = [&](const Warning& w) {
    long set = -1;
    for (std::size_t k = 0; k < s.overrides.size(); ++k)
      if (w.where.file == command_line_source(s.overrides[k])) set = static_cast<long>(k);
    return std::tuple(set, w.where.line, w.where.column);
  };
  std::stable_sort(s.warnings.begin(), s.warnings.end(),
                   [&](const Warning& a, const Warning& b) { return rank(a) < rank(b); });
}

}  // namespace

Scene load_scene(const std::string& file, const std::vector<std::string>& overrides) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(SourceLocation{file, 0, 0}, "cannot open scene file");
  std::ostringstream text;
  text << in.rdbuf();
  return load_scene_text(text.str(), file, overrides);
}

Scene load_scene_text(const std::string& text, const std::string& file, const std::vector<std::string>& overrides) {
  const toml::table root = parse_scene_text(text, file, overrides);
  reject_unknown_blocks(root, file);
  Scene s;
  s.file = file;
  s.overrides = overrides;
  read_settings_blocks(s, root);
  resolve_grid(s);
  resolve_boundaries(s);
  read_materials(s, root);
  read_bodies(s, root);
  read_body_force(s, root);
  read_contact(s, root);
  read_detonation(s, root);
  read_mixed_cells(s, root);
  check_node_memory(s);
  read_monitors(s, root);
  read_events(s, root);
  collect_key_warnings(s);
  check_bodies_in_grid(s);
  warn_spherical_leaves_out(s);
  sort_warnings(s);
  return s;
}

std::string Scene::effective_toml() const {
  std::ostringstream os;
  os << "# Effective scene: every key with the value that ran, in internal units (cm, g, us;\n"
     << "# pressure in 100 GPa). Keys marked 'default' were not given. Source: " << file << "\n";
  for (const auto& o : overrides) os << "# override: --set " << o << "\n";
  for (const Block* b : {&run, &grid, &numerics, &viscosity, &boundaries, &output})
    os << "\n[" << b->path() << "]\n" << b->to_toml();
  if (!body_force_type.empty()) os << "\n[body_force]\n" << body_force.to_toml();
  if (contact) os << "\n[contact]\n" << contact->to_toml();
  if (mixed_cells) os << "\n[mixed_cells]\n" << mixed_cells->to_toml();
  for (const auto& m : monitor_blocks) os << "\n[[monitors]]\n" << m.to_toml();
  for (const auto& e : event_blocks) os << "\n[[events]]\n" << e.to_toml();
  for (std::size_t k = 0; k < material_blocks.size(); ++k) {
    os << "\n[[materials]]\n" << material_blocks[k].to_toml();
    os << "[materials.eos]\n" << eos_blocks[k].to_toml();
    if (strength_blocks[k]) os << "[materials.strength]\n" << strength_blocks[k]->to_toml();
    if (fracture_blocks[k]) os << "[materials.fracture]\n" << fracture_blocks[k]->to_toml();
  }
  // Shapes are listed in reading order; each body's shape blocks follow it (subtractions after
  // their parent), so the nesting can be rebuilt from the paths.
  std::size_t shape_k = 0;
  for (std::size_t k = 0; k < body_blocks.size(); ++k) {
    os << "\n[[bodies]]\n" << body_blocks[k].to_toml();
    const std::string prefix = "bodies." + std::to_string(k) + ".shape";
    while (shape_k < shape_blocks.size() && shape_blocks[shape_k].path().rfind(prefix, 0) == 0) {
      const auto& sb = shape_blocks[shape_k++];
      std::string header = sb.path() == prefix ? "bodies.shape" : "bodies.shape.subtract";
      os << (sb.path() == prefix ? "[" : "[[") << header << (sb.path() == prefix ? "]\n" : "]]\n") << sb.to_toml();
    }
  }
  return os.str();
}

std::string scene_reference_markdown() {
  std::ostringstream os;
  os << "# Scene reference\n\n"
     << "Generated by `build/bin/inchm keys --markdown` from the key tables the solver validates scenes with;\n"
     << "do not edit by hand. Give a dimensional value as a string with a unit (\"0.7 GPa\", \"2.1 km/s\",\n"
     << "\"0.02 cm\"). A bare number is read in internal units (cm, g, us; pressure in Mbar = 100 GPa), with a\n"
     << "warning naming the key and that unit unless it is 0; the internal units written out (\"1.5 Mbar\",\n"
     << "\"0.2 cm/us\") are read exactly as the bare number. Unknown keys are errors.\n\n";
  for (const BlockSpec* b : {&specs::run(), &specs::grid(), &specs::numerics(), &specs::viscosity(),
                             &specs::boundaries(), &specs::output(), &specs::material()})
    os << block_reference_markdown(*b);
  for (const auto& [name, entry] : eos_registry()) os << block_reference_markdown(*entry.spec);
  os << "Optional `[materials.strength]` sub-table (absent: no strength, the material is a fluid), one of:\n\n";
  for (const auto& [name, entry] : strength_registry()) os << block_reference_markdown(*entry.spec);
  os << "Optional `[materials.fracture]` sub-table (absent: the material never fails), one of:\n\n";
  for (const auto& [name, entry] : fracture_registry()) os << block_reference_markdown(*entry.spec);
  for (const BlockSpec* b : {&specs::body(), &specs::rectangle(), &specs::disc(), &specs::polygon()})
    os << block_reference_markdown(*b);
  os << "A shape may subtract others: `[[bodies.shape.subtract]]` tables with the same keys as a shape.\n";
  os << "\nOptional `[body_force]` block (absent: no body force), one of:\n\n";
  for (const BlockSpec* b : {&specs::gravity(), &specs::manufactured_wave()}) os << block_reference_markdown(*b);
  os << "\n## Monitors\n\nMeasurements during the run: `[[monitors]]` tables; their numbers go to summary.json "
        "`metrics`.\n\n";
  for (const auto& [name, entry] : monitor_registry()) os << block_reference_markdown(*entry.spec);
  os << "\n## Contact\n\nOptional `[contact]` block (absent: the bodies share one velocity field and stick where they "
        "touch).\n\n";
  os << block_reference_markdown(specs::contact());
  os << "\n## Detonation\n\nOptional `[detonation]` block (absent: no explosive burns).\n\n";
  os << block_reference_markdown(specs::detonation());
  os << "\n## Mixed cells\n\nOptional `[mixed_cells]` block (absent: method \"none\").\n\n";
  os << block_reference_markdown(specs::mixed_cells());
  os << "\n## Events\n\nOptional `[[events]]` tables: what the run does at given times or steps.\n\n";
  os << block_reference_markdown(specs::event());
  return os.str();
}

}  // namespace inchm::scene
