#pragma once
// The byte layout of one FrameSnapshot in a cache frame record (docs/cache-format.md,
// "Frame record"). Little-endian, doubles as their bit patterns: Decode(Encode(s)) is s, bit
// for bit. The decoder is written for hostile bytes: every count is checked against the bytes
// left before anything is allocated, every index against its range.
#include <cstdint>
#include <string>
#include <string_view>

#include "core/status.h"
#include "snapshot/snapshot.h"

namespace guidesim {

// Checks what the decoder would refuse, so that a writer never writes a frame it cannot
// read back: poses.size() == body_count, guide and mesh bodies in [0, body_count) and
// strictly increasing, triangle indices in range, every count within the 32-bit fields.
// The message has no file context ("guide 2 names body 7, past the 3 bodies").
Status ValidateSnapshot(const FrameSnapshot& s, std::int64_t body_count);

// Appends the encoding of `s` (which must pass ValidateSnapshot) to *out.
void EncodeSnapshot(const FrameSnapshot& s, std::string* out);

// Decodes one frame record's payload, written for a scene of `body_count` bodies. The
// whole payload must be used. On error *out is unspecified and the message says what is
// wrong ("the pose count is 4, the cache has 3 bodies").
Status DecodeSnapshot(std::string_view payload, std::int64_t body_count, FrameSnapshot* out);

}  // namespace guidesim
