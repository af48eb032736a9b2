// The processes of the solver. Adding one: its folder under solver/processes/ and one line here
// (docs/processes.md). The order is the order in which their stages are placed (a later
// process's stage placed before the same anchor lands closer to it) and in which their ledger
// terms and snapshot datasets are listed.
#include "processes/body_force/body_force_process.hpp"
#include "processes/contact/contact_process.hpp"
#include "processes/detonation/detonation_process.hpp"
#include "processes/fracture/fracture_process.hpp"
#include "processes/mixed_cells/mixed_cells_process.hpp"
#include "processes/process.hpp"
#include "processes/reprojection/reprojection_process.hpp"
#include "processes/separation/separation_process.hpp"
#include "processes/shock_smoothing/shock_smoothing_process.hpp"
#include "processes/splitting/particle_splitting_process.hpp"
#include "processes/stability_audit/stability_audit_process.hpp"
#include "processes/strength/strength_process.hpp"
#include "processes/volume_audit/volume_audit_process.hpp"

namespace inchm {

const ProcessRegistry& process_registry() {
  static const ProcessRegistry registry{
      body_force_process(),         contact_process(),      reprojection_process(),    strength_process(),
      fracture_process(),           separation_process(),   shock_smoothing_process(), stability_audit_process(),
      particle_splitting_process(), volume_audit_process(), detonation_process(),      mixed_cells_process(),
  };
  return registry;
}

}  // namespace inchm
