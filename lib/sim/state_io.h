#pragma once
// A State as bytes, and back (the simulation cache's checkpoints, and the restart tests that
// compare states with memcmp). Little-endian, doubles as their bit patterns (core/bytes.h):
// EncodeState(DecodeState(bytes)) == bytes, and a World made from the decoded State continues
// bit for bit as the one it was saved from.
#include <string>
#include <string_view>

#include "core/status.h"
#include "scene/model.h"
#include "sim/world.h"

namespace guidesim {

// Bumped whenever State gains, loses or changes a field.
inline constexpr std::uint32_t kStateFormatVersion = 2;  // 2: State::substeps_last

// Appends the bytes of `state` to *out.
void EncodeState(const State& state, std::string* out);
std::string EncodeState(const State& state);

// Reads a State written by EncodeState for a World of `model`: the counts must fit the model
// (bodies, joints; contacts between its bodies). An error names what does not fit.
Status DecodeState(std::string_view bytes, const Model& model, State* out);

}  // namespace guidesim
