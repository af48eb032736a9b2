#pragma once
/// @file volume_audit_process.hpp
/// @brief The volume-consistency audit (run.volume_check, on by default): the particles'
/// volumes must keep filling the space they occupy. A scheme that fails the patch test (point
/// linear hats) or lets particle-scale noise grow inflates the volumes inside the material
/// while the particles stay where they are; the run stops with exit 3 and a message that says
/// by how much and where.

#include "processes/process.hpp"

namespace inchm {

ProcessSpec volume_audit_process();

}  // namespace inchm
