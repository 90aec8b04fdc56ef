#pragma once
// Telemetry CSV (scene format v1, "Outputs"): one row per body per control timestep,
// starting at time = 0. Numbers are written in the shortest form that reads back exactly.
#include <cstdint>
#include <string>

#include "sim/world.h"

namespace guidesim {

// The header line, exactly as the format specifies (without the newline).
const char* TelemetryHeader();

// Appends the rows of every body for the world's current state to *out.
void AppendTelemetryRows(const World& world, std::string* out);

// The contacts CSV (simulate --contacts-csv; issues 11, 23): one row per body pair that
// touched in any substep of a control timestep (World::ContactReports): the timestep's mean
// force and torque, its peak depths. Forces in N on body_a,
// torques in N m on body_a about its centre of mass, depths in m, area in m^2, the centre of
// pressure in world m, the normal into body_a, substeps the count of that timestep.
const char* ContactsHeader();
// Returns the count of rows appended.
std::int64_t AppendContactRows(const World& world, std::string* out);

// The events CSV (simulate --events-csv; docs/guidance.md, "Scripts"): one row per script
// transition, in the order they fired: time (s), script, from (empty at the script's start),
// to, and the event ("start", "contact a b", "key_reached b 3", "after 1.5", ...). Names
// are plain (the name rule has no comma or quote), so no field needs quoting.
const char* EventsHeader();
void AppendEventRow(const World& world, const ScriptLogEntry& e, std::string* out);

// The shortest decimal text that reads back to exactly `value` (std::to_chars).
void AppendNumber(double value, std::string* out);

}  // namespace guidesim
