#pragma once
// Which file format versions this build reads, which otl release wrote each, and the
// sentence a tool prints for a file of another version (docs/model-format.md,
// "Compatibility").  Only the magic and version fields are looked at.

#include <cstddef>
#include <cstdint>

#include "otl/core/span.hpp"
#include "otl/core/status.hpp"

namespace otl::orf {

constexpr std::uint32_t kCheckpointMagic = 0x434C544FU;  // "OTLC" in file order
/// Checkpoint format written.  3: trees may be younger than their forest (fleet merge).  2 is
/// read as well (the same layout with the stricter age rule); 1 (otl 0.1.0's fixed per-tree
/// pools, no replacement) is refused.  docs/model-format.md, "Compatibility".
constexpr std::uint16_t kCheckpointVersion = 3;
constexpr std::uint16_t kOldestCheckpointVersionRead = 2;

enum class ModelFileKind : std::uint8_t { unknown = 0, compact_model, checkpoint };

struct FileFormat {
  ModelFileKind kind = ModelFileKind::unknown;
  std::uint16_t version = 0;  ///< as stored (0 for an unknown kind)
};

/// Kind (by magic) and format version of a model file; unknown for fewer than 6 bytes or
/// another magic.
FileFormat identify_model_file(ConstByteSpan bytes) noexcept;

/// True when this build reads format `version` of `kind`.
bool reads_format(ModelFileKind kind, std::uint16_t version) noexcept;

/// The otl release that introduced format `version` of `kind` ("0.1.0"); nullptr for a
/// version no release of this build's past wrote (a newer otl, or none).
const char* release_of_format(ModelFileKind kind, std::uint16_t version) noexcept;

/// For a file whose version this build does not read, one sentence into out (NUL-terminated,
/// cut to capacity - 1 characters), e.g. "checkpoint format 4 was written by an otl newer
/// than this one; this is otl 0.2.0, which reads checkpoint formats 2, 3".  Returns its length;
/// 0 (and out = "") when the version is readable or the kind unknown.
std::size_t describe_unreadable_format(ConstByteSpan bytes, char* out, std::size_t capacity) noexcept;

/// Why a decoder refused bytes with status s, into out like describe_unreadable_format():
/// that sentence for a format version this build does not read, else the status's name.
std::size_t describe_refusal(ConstByteSpan bytes, Status s, char* out, std::size_t capacity) noexcept;

}  // namespace otl::orf
