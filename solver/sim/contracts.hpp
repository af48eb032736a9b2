#pragma once
/// @file contracts.hpp
/// @brief Checks that a step plan's stages can run in that order.
///
/// Arrays are named logically. Some logical arrays share one storage array (the constrained
/// v^n the predictor reads lives in the grid's half-step velocity arrays until advance_nodes
/// overwrites them); the check follows what each storage array holds through the step:
///  - every array a stage reads holds what the stage expects: carried from the previous step
///    (state) or written earlier in this step and not overwritten since; a read "X@n" needs
///    X as the step found it, before any stage advanced it (the deviator update's x^n, V^n);
///  - a stage borrows a scratch array only when no later stage still needs its contents;
///  - at the end of the step every carried array holds its own contents again (the next step
///    starts from them).

#include <string>
#include <vector>

#include "sim/step_plan.hpp"

namespace inchm {

/// The storage a logical array lives in (itself unless it shares one).
std::string storage_of(const std::string& logical);

/// Throws std::logic_error naming the stage and the array at the first violation. `carried`:
/// the logical arrays valid at the start of a step.
void check_contracts(const StepPlan& plan, const std::vector<std::string>& carried);

}  // namespace inchm
