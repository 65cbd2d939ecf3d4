#pragma once
// Which file format versions this build reads, which otl release wrote each, the writer's
// release stamped into the newer formats, and the sentence a tool prints for a file of
// another version (docs/model-format.md, "Compatibility").  Only the first 14 bytes (magic,
// version, release stamp) are looked at.

#include <cstddef>
#include <cstdint>

#include "otl/core/span.hpp"
#include "otl/core/status.hpp"
#include "otl/core/version.hpp"

namespace otl::orf {

constexpr std::uint32_t kCheckpointMagic = 0x434C544FU;  // "OTLC" in file order
/// Checkpoint format written.  4: format 3 with the writer's release stamp.  3 (trees may be
/// younger than their forest: fleet merge) and 2 (the same layout with the stricter age rule)
/// are read as well; 1 (otl 0.1.0's fixed per-tree pools, no replacement) is refused.
/// docs/model-format.md, "Compatibility".
constexpr std::uint16_t kCheckpointVersion = 4;
constexpr std::uint16_t kOldestCheckpointVersionRead = 2;
/// Framing before the config: magic, version, [release stamp,] reserved, total size.
constexpr std::size_t kCheckpointV3FramingBytes = 16;  // formats 2 and 3
constexpr std::size_t kCheckpointFramingBytes = 24;    // format 4

/// An otl release (`project(otl VERSION ...)`).  0.0.0 is no release: "not recorded".
struct Release {
  std::uint16_t major = 0;
  std::uint16_t minor = 0;
  std::uint16_t patch = 0;

  constexpr bool known() const noexcept { return major != 0 || minor != 0 || patch != 0; }
  constexpr bool operator==(const Release& o) const noexcept {
    return major == o.major && minor == o.minor && patch == o.patch;
  }
  constexpr bool operator!=(const Release& o) const noexcept { return !(*this == o); }
  constexpr bool operator<(const Release& o) const noexcept {
    if (major != o.major) return major < o.major;
    if (minor != o.minor) return minor < o.minor;
    return patch < o.patch;
  }
};

/// This build's release, the one its writers stamp.
constexpr Release kThisRelease{static_cast<std::uint16_t>(kVersionMajor), static_cast<std::uint16_t>(kVersionMinor),
                               static_cast<std::uint16_t>(kVersionPatch)};
/// The release stamp: 8 bytes right after the u16 format version (offset 6) — u16 major,
/// u16 minor, u16 patch, u16 reserved 0 — in compact model formats >= 2 and checkpoint
/// formats >= 4, and (a promise, docs/model-format.md) in every later format of both, so an
/// older build can name the release of a file it cannot read.  Every field after it sits 8
/// bytes further than in the format before (compact model 1, checkpoint 3).
constexpr std::size_t kReleaseStampAt = 6;
constexpr std::size_t kReleaseStampBytes = 8;
constexpr std::uint16_t kFirstStampedCompactModelVersion = 2;
constexpr std::uint16_t kFirstStampedCheckpointVersion = 4;
/// The first release that stamps its files: a stamp before it is damage (no such writer).
constexpr Release kFirstStampingRelease{0, 3, 0};
static_assert(!(kThisRelease < kFirstStampingRelease), "this build stamps a release the readers would refuse");

enum class ModelFileKind : std::uint8_t { unknown = 0, compact_model, checkpoint };

struct FileFormat {
  ModelFileKind kind = ModelFileKind::unknown;
  std::uint16_t version = 0;  ///< as stored (0 for an unknown kind)
  /// The writer's release from the stamp of a stamped format (>= kFirstStampingRelease, else
  /// 0.0.0); 0.0.0 as well for a format without one (compact model 1, checkpoints 1-3).
  Release writer{};
};

/// Kind (by magic), format version and stamped writer release of a model file; unknown for
/// fewer than 6 bytes or another magic (and no writer for fewer than 14 bytes).
FileFormat identify_model_file(ConstByteSpan bytes) noexcept;

/// True when format `version` of `kind` carries the release stamp.
bool stamps_release(ModelFileKind kind, std::uint16_t version) noexcept;

/// Reads the stamp of a file of a stamped format: ok, or corrupt_data for a reserved field
/// != 0 or a release before kFirstStampingRelease (the decoders' check); the caller has
/// checked that bytes holds at least kReleaseStampAt + kReleaseStampBytes bytes.
Status read_release_stamp(ConstByteSpan bytes, Release& writer) noexcept;
/// Writes this build's stamp at kReleaseStampAt (out holds at least 14 bytes).
void write_release_stamp(std::uint8_t* out) noexcept;

/// Size of the header (compact model) or framing (checkpoint) of format `version`: the
/// bytes before the content; 0 for an unknown kind.
std::size_t header_bytes(ModelFileKind kind, std::uint16_t version) noexcept;

/// The learned content's fingerprint: CRC-32 of the bytes after the header (compact model)
/// or framing (checkpoint) and before the trailing CRC, so it is the same for every format
/// version of one forest and never moves with the writer's release.  0 for bytes of an
/// unknown kind or too short for their header.  Does not validate (open/restore do).
std::uint32_t content_fingerprint(ConstByteSpan bytes) noexcept;

/// True when this build reads format `version` of `kind`.
bool reads_format(ModelFileKind kind, std::uint16_t version) noexcept;

/// The otl release that introduced format `version` of `kind` ("0.1.0"); nullptr for a
/// version no release of this build's past wrote (a newer otl, or none).
const char* release_of_format(ModelFileKind kind, std::uint16_t version) noexcept;

/// "0.3.0" into out (NUL-terminated, cut to capacity - 1 characters); returns its length.
std::size_t format_release(Release release, char* out, std::size_t capacity) noexcept;

/// Who wrote a model file, into out like format_release(): "otl 0.3.0" from a stamp;
/// "otl 0.1.0 or later (compact model format 1 records no release)" for an unstamped format
/// this build knows; "" for an unknown kind.
std::size_t describe_writer(ConstByteSpan bytes, char* out, std::size_t capacity) noexcept;

/// For a file whose version this build does not read, one sentence into out (NUL-terminated,
/// cut to capacity - 1 characters), e.g. "checkpoint format 5 was written by otl 0.5.0; this
/// is otl 0.3.0, which reads checkpoint formats 2, 3, 4" (for a newer format the writer from
/// the file's stamp when that names a release after this one, else "an otl newer than this
/// one"; for an older format the release from the history table).  Returns its length;
/// 0 (and out = "") when the version is readable or the kind unknown.
std::size_t describe_unreadable_format(ConstByteSpan bytes, char* out, std::size_t capacity) noexcept;

/// Why a decoder refused bytes with status s, into out like describe_unreadable_format():
/// that sentence for a format version this build does not read, else the status's name.
std::size_t describe_refusal(ConstByteSpan bytes, Status s, char* out, std::size_t capacity) noexcept;

}  // namespace otl::orf
