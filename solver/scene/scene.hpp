#pragma once
/// @file scene.hpp
/// @brief A scene file (TOML) read, validated and resolved into typed settings.
///
/// Blocks: [run] [grid] [numerics] [viscosity] [boundaries] [output], [[materials]] with a
/// [materials.eos] sub-table, [[bodies]] with a [bodies.shape] sub-table (shapes can subtract
/// others: [[bodies.shape.subtract]]). Every key is declared in scene_specs.cpp; unknown keys
/// are errors. `--set a.b.c=value` overrides patch the TOML tree before validation, so they are
/// checked exactly like file keys.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "grid/geometry.hpp"
#include "scene/block.hpp"
#include "shape/shape_functions.hpp"

namespace inchm {
class Eos;
class StrengthModel;
class BodyForce;
class FractureModel;
}  // namespace inchm

namespace inchm::scene {

enum class BoundaryKind { Wall, Symmetry, Axis, Outflow, Piston };
enum class Side { XMin = 0, XMax = 1, YMin = 2, YMax = 3 };
const char* side_name(Side s);

struct BoundarySetting {
  BoundaryKind kind = BoundaryKind::Wall;
  double velocity = 0;  ///< piston: prescribed normal velocity, positive into the domain [cm/us]
  double friction = 0;  ///< wall: Coulomb coefficient mu (0 = free slip)
};

/// A 2D region: a primitive minus any number of subtracted regions.
struct Region {
  std::string type;            ///< rectangle | disc | polygon
  std::vector<double> params;  ///< rectangle: x0 x1 y0 y1; disc: cx cy r r_inner; polygon: x0 y0 x1 y1 ...
  std::vector<Region> subtract;
  bool contains(double x, double y) const;
  /// Bounding box {x0, x1, y0, y1}.
  std::array<double, 4> bounds() const;
};

struct BodySetting {
  std::string material;
  int material_index = 0;
  Region region;
  double density = 0;
  enum class EnergyGiven { None, Pressure, Specific, Total } energy_given = EnergyGiven::None;
  double energy_value = 0;  ///< pressure [100 GPa], E [cm^2/us^2] or total [g cm^2/us^2]
  double velocity_x = 0, velocity_y = 0;
  double radial_velocity = 0;  ///< added along (r - centre)/|r - centre| [cm/us]
  double centre_x = 0, centre_y = 0;
  int particles_per_cell = 2;  ///< per direction
  double perturbation = 0;     ///< random offset, fraction of the particle spacing
  long seed = 1;
};

/// A material's models, built once while the scene is read (building them validates their keys
/// against each other) and shared by every Simulation of the scene; they hold no state.
struct MaterialModels {
  std::shared_ptr<const Eos> eos;
  std::shared_ptr<const StrengthModel> strength;  ///< null: no strength (a fluid)
  std::shared_ptr<const FractureModel> fracture;  ///< null: the material never fails
};

struct Scene {
  std::string file;
  // Validated blocks, kept for the effective scene.
  Block run, grid, numerics, viscosity, boundaries, output;
  std::vector<Block> material_blocks, eos_blocks, body_blocks, shape_blocks;
  /// [materials.strength] per material; empty where the material has no strength (a fluid).
  std::vector<std::optional<Block>> strength_blocks;
  /// [materials.fracture] per material; empty where the material never fails.
  std::vector<std::optional<Block>> fracture_blocks;
  Block body_force;                   ///< [body_force], when body_force_type is not empty
  std::string body_force_type;        ///< "gravity" | "manufactured_wave" | "" (none)
  std::vector<Block> monitor_blocks;  ///< [[monitors]] (measurements during the run)
  std::vector<Block> event_blocks;    ///< [[events]]: the interrupt table (sim/events.hpp)
  std::optional<Block> contact;       ///< [contact]: one velocity field per body (M6); absent: one shared field
  std::optional<Block> detonation;    ///< [detonation]: a programmed burn of one explosive material (M17)
  std::optional<Block> mixed_cells;   ///< [mixed_cells]: the concentration method in mixed cells (M10); absent: off
  std::vector<std::string> overrides;
  /// What was read but probably not meant (bare numbers in dimensional keys, bodies partly
  /// outside the grid): file ones by line, then the --set ones. The command line prints them on
  /// stderr; a run's output may list them too.
  std::vector<Warning> warnings;

  // Resolved settings.
  Geometry geometry;
  double x_min = 0, x_max = 0, y_min = 0, y_max = 0, cell = 0;
  int cells_x = 0, cells_y = 0;
  ShapeKind shape = ShapeKind::Gimp;
  std::array<BoundarySetting, 4> sides{};
  std::vector<std::string> material_names;
  std::vector<MaterialModels> material_models;        ///< per material, as material_names
  std::shared_ptr<const BodyForce> body_force_model;  ///< [body_force]; null without one
  std::vector<BodySetting> bodies;

  const BoundarySetting& side(Side s) const { return sides[static_cast<int>(s)]; }

  /// The effective scene as TOML: every key with its value in internal units, defaults marked.
  std::string effective_toml() const;
};

/// Whether the scene has a fluid the gas-dynamic processes act on: a material without strength
/// and without a fracture model (the scene-level form of Simulation::is_fluid).
inline bool has_fluid(const Scene& s) {
  for (const auto& m : s.material_models)
    if (!m.strength && !m.fracture) return true;
  return false;
}

/// Read and validate a scene. Throws InputError (FILE:LINE:COL: error: ...) on anything wrong.
Scene load_scene(const std::string& file, const std::vector<std::string>& overrides);

/// load_scene on text already in memory; `file` names it in errors and in the effective scene
/// (load_scene reads the file and calls this; the fuzzer calls it directly).
Scene load_scene_text(const std::string& text, const std::string& file, const std::vector<std::string>& overrides);

/// Markdown reference of every block and model, from the same key tables that validate scenes.
std::string scene_reference_markdown();

}  // namespace inchm::scene
