#pragma once
/// @file particle_splitting_process.hpp
/// @brief Near-vacuum continuity (numerics.split_volume): a fluid particle whose volume has
/// grown past split_volume cells is replaced by four children that fill its domain, so an
/// expanding gas keeps filling its cells instead of leaving a void between a few particles of
/// runaway volume. Mass, momentum and energy are kept exactly by construction.

#include "processes/process.hpp"

namespace inchm {

ProcessSpec particle_splitting_process();

}  // namespace inchm
