#pragma once
/// @file stability_audit_process.hpp
/// @brief The instability detector (run.instability_check, on by default): an audit of the
/// fluid particles' reversible work that stops a run whose scheme creates kinetic energy out of
/// internal energy without compression or expansion (an anti-dissipative instability), with
/// exit 3 and a message that says what grew and where.

#include "processes/process.hpp"

namespace inchm {

ProcessSpec stability_audit_process();

}  // namespace inchm
