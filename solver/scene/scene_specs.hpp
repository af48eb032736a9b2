#pragma once
/// @file scene_specs.hpp
/// @brief The declared keys of every scene block (one table per block).

#include "scene/keys.hpp"

namespace inchm::scene::specs {

const BlockSpec& run();
const BlockSpec& grid();
const BlockSpec& numerics();
const BlockSpec& viscosity();
const BlockSpec& boundaries();
const BlockSpec& output();
const BlockSpec& material();
const BlockSpec& body();
const BlockSpec& rectangle();
const BlockSpec& disc();
const BlockSpec& polygon();
const BlockSpec& gravity();
const BlockSpec& manufactured_wave();
const BlockSpec& contact();
const BlockSpec& detonation();
const BlockSpec& mixed_cells();
const BlockSpec& event();

}  // namespace inchm::scene::specs
