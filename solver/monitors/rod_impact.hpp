#pragma once
/// @file rod_impact.hpp
/// @brief Monitor "rod_impact" (the Taylor test's measurements): its keys and its factory, for
/// the monitor registry. Definitions in rod_impact.cpp.

#include "monitors/monitor.hpp"

namespace inchm {

const scene::BlockSpec& rod_impact_spec();
std::unique_ptr<Monitor> make_rod_impact(const scene::Block& b, const scene::Scene& scene, const Simulation& sim,
                                         std::string name);

}  // namespace inchm
