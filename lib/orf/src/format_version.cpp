#include "otl/orf/format_version.hpp"

#include "little_endian.hpp"
#include "otl/core/crc32.hpp"
#include "otl/core/version.hpp"
#include "otl/orf/compact_model.hpp"

namespace otl::orf {
namespace {

/// One format version and the release that introduced it.
struct FormatRelease {
  std::uint16_t version;
  const char* release;
  bool read;  ///< read by this build
};

// The history of both formats; a new version adds a row (and keeps `read` of the previous
// one unless docs/model-format.md says why it cannot).
// Compact model 2 and checkpoint 4 add the release stamp (issue 20); checkpoint 3 (fleet
// merge) was written by 0.3.0's development builds before the stamp came.
constexpr FormatRelease kCompactModelHistory[] = {{1, "0.1.0", true}, {2, "0.3.0", true}};
constexpr FormatRelease kCheckpointHistory[] = {
    {1, "0.1.0", false}, {2, "0.2.0", true}, {3, "0.3.0", true}, {4, "0.3.0", true}};
constexpr std::size_t kCompactModelRows = sizeof kCompactModelHistory / sizeof kCompactModelHistory[0];
constexpr std::size_t kCheckpointRows = sizeof kCheckpointHistory / sizeof kCheckpointHistory[0];
static_assert(kCompactModelHistory[kCompactModelRows - 1U].version == kCompactModelVersion,
              "the last row is the version this build writes");
static_assert(kCheckpointHistory[kCheckpointRows - 1U].version == kCheckpointVersion,
              "the last row is the version this build writes");

template <std::size_t N>
const FormatRelease* find(const FormatRelease (&history)[N], std::uint16_t version) noexcept {
  for (const FormatRelease& row : history) {
    if (row.version == version) return &row;
  }
  return nullptr;
}

constexpr std::size_t kPeekBytes = kReleaseStampAt + kReleaseStampBytes;

const FormatRelease* find(ModelFileKind kind, std::uint16_t version) noexcept {
  if (kind == ModelFileKind::compact_model) return find(kCompactModelHistory, version);
  if (kind == ModelFileKind::checkpoint) return find(kCheckpointHistory, version);
  return nullptr;
}

/// Appends text to a bounded C string.
struct Text {
  char* out;
  std::size_t capacity;
  std::size_t length = 0;
  void add(const char* s) noexcept {
    for (; *s != '\0'; ++s) {
      if (length + 1U < capacity) out[length++] = *s;
    }
    if (capacity != 0) out[length] = '\0';
  }
  void add(std::uint32_t v) noexcept {
    char digits[12];
    std::size_t n = 0;
    do {
      digits[n++] = static_cast<char>('0' + v % 10U);
      v /= 10U;
    } while (v != 0);
    char s[12];
    for (std::size_t i = 0; i < n; ++i) s[i] = digits[n - 1U - i];
    s[n] = '\0';
    add(s);
  }
  void add(Release r) noexcept {
    add(std::uint32_t{r.major});
    add(".");
    add(std::uint32_t{r.minor});
    add(".");
    add(std::uint32_t{r.patch});
  }
};

const char* kind_name(ModelFileKind kind) noexcept {
  return kind == ModelFileKind::checkpoint ? "checkpoint" : "compact model";
}

Release load_release(const std::uint8_t* stamp) noexcept {
  return Release{detail::load_u16(stamp), detail::load_u16(stamp + 2), detail::load_u16(stamp + 4)};
}

/// " format 2" or " formats 2, 3": the versions this build reads.
template <std::size_t N>
void add_readable(Text& text, const FormatRelease (&history)[N]) noexcept {
  std::size_t readable = 0;
  for (const FormatRelease& row : history) readable += row.read ? 1U : 0U;
  text.add(readable == 1 ? " format" : " formats");
  std::size_t listed = 0;
  for (const FormatRelease& row : history) {
    if (!row.read) continue;
    text.add(listed == 0 ? " " : ", ");
    text.add(row.version);
    ++listed;
  }
}

}  // namespace

FileFormat identify_model_file(ConstByteSpan bytes) noexcept {
  FileFormat f;
  if (bytes.size() < kReleaseStampAt) return f;
  const std::uint32_t magic = detail::load_u32(bytes.data());
  if (magic == kCompactModelMagic) f.kind = ModelFileKind::compact_model;
  if (magic == kCheckpointMagic) f.kind = ModelFileKind::checkpoint;
  if (f.kind == ModelFileKind::unknown) return f;
  f.version = detail::load_u16(bytes.data() + 4);
  if (stamps_release(f.kind, f.version) && bytes.size() >= kPeekBytes) {
    // Only the release is read: the reserved field may mean something in a newer format.
    const Release writer = load_release(bytes.data() + kReleaseStampAt);
    if (!(writer < kFirstStampingRelease)) f.writer = writer;
  }
  return f;
}

bool stamps_release(ModelFileKind kind, std::uint16_t version) noexcept {
  if (kind == ModelFileKind::compact_model) return version >= kFirstStampedCompactModelVersion;
  if (kind == ModelFileKind::checkpoint) return version >= kFirstStampedCheckpointVersion;
  return false;
}

Status read_release_stamp(ConstByteSpan bytes, Release& writer) noexcept {
  writer = Release{};
  if (bytes.size() < kPeekBytes) return Status::truncated;
  const std::uint8_t* stamp = bytes.data() + kReleaseStampAt;
  const Release r = load_release(stamp);
  if (detail::load_u16(stamp + 6) != 0U || r < kFirstStampingRelease) return Status::corrupt_data;
  writer = r;
  return Status::ok;
}

void write_release_stamp(std::uint8_t* out) noexcept {
  std::uint8_t* stamp = out + kReleaseStampAt;
  detail::store_u16(stamp, kThisRelease.major);
  detail::store_u16(stamp + 2, kThisRelease.minor);
  detail::store_u16(stamp + 4, kThisRelease.patch);
  detail::store_u16(stamp + 6, 0);
}

std::size_t header_bytes(ModelFileKind kind, std::uint16_t version) noexcept {
  const std::size_t stamp = stamps_release(kind, version) ? kReleaseStampBytes : 0U;
  if (kind == ModelFileKind::compact_model) return kCompactModelV1HeaderBytes + stamp;
  if (kind == ModelFileKind::checkpoint) return kCheckpointV3FramingBytes + stamp;
  return 0;
}

std::uint32_t content_fingerprint(ConstByteSpan bytes) noexcept {
  const FileFormat f = identify_model_file(bytes);
  const std::size_t from = header_bytes(f.kind, f.version);
  if (from == 0 || bytes.size() < from + 4U) return 0;
  return crc32(bytes.subspan(from, bytes.size() - 4U - from));
}

bool reads_format(ModelFileKind kind, std::uint16_t version) noexcept {
  const FormatRelease* row = find(kind, version);
  return row != nullptr && row->read;
}

const char* release_of_format(ModelFileKind kind, std::uint16_t version) noexcept {
  const FormatRelease* row = find(kind, version);
  return row != nullptr ? row->release : nullptr;
}

std::size_t format_release(Release release, char* out, std::size_t capacity) noexcept {
  Text text{out, capacity};
  text.add(release);
  return text.length;
}

std::size_t describe_writer(ConstByteSpan bytes, char* out, std::size_t capacity) noexcept {
  Text text{out, capacity};
  text.add("");
  const FileFormat f = identify_model_file(bytes);
  if (f.kind == ModelFileKind::unknown) return 0;
  if (f.writer.known()) {
    text.add("otl ");
    text.add(f.writer);
    return text.length;
  }
  text.add("not recorded in ");
  text.add(kind_name(f.kind));
  text.add(" format ");
  text.add(f.version);
  if (const char* introduced = release_of_format(f.kind, f.version)) {
    text.add(" (written from otl ");
    text.add(introduced);
    text.add(" on)");
  }
  return text.length;
}

std::size_t describe_unreadable_format(ConstByteSpan bytes, char* out, std::size_t capacity) noexcept {
  Text text{out, capacity};
  text.add("");
  const FileFormat f = identify_model_file(bytes);
  if (f.kind == ModelFileKind::unknown || reads_format(f.kind, f.version)) return 0;
  const bool checkpoint = f.kind == ModelFileKind::checkpoint;
  const char* name = kind_name(f.kind);
  const FormatRelease* row = find(f.kind, f.version);
  const FormatRelease* newest =
      checkpoint ? &kCheckpointHistory[kCheckpointRows - 1U] : &kCompactModelHistory[kCompactModelRows - 1U];
  text.add(name);
  text.add(" format ");
  text.add(f.version);
  // Only a release after this one writes a format this build does not know: a stamp that
  // says otherwise (a patched or damaged file, a development build) names no one.
  const bool newer = f.version > newest->version;
  if (newer && kThisRelease < f.writer) {
    text.add(" was written by otl ");
    text.add(f.writer);
  } else if (row != nullptr) {
    text.add(" was written by otl ");
    text.add(row->release);
  } else if (newer) {
    text.add(" was written by an otl newer than this one");
  } else {
    text.add(" is no format any otl wrote");
  }
  text.add("; this is otl ");
  text.add(kVersion);
  text.add(", which reads ");
  text.add(name);
  if (checkpoint) {
    add_readable(text, kCheckpointHistory);
  } else {
    add_readable(text, kCompactModelHistory);
  }
  return text.length;
}

std::size_t describe_refusal(ConstByteSpan bytes, Status s, char* out, std::size_t capacity) noexcept {
  if (s == Status::unsupported_version) {
    const std::size_t n = describe_unreadable_format(bytes, out, capacity);
    if (n != 0) return n;
  }
  Text text{out, capacity};
  text.add(to_string(s));
  return text.length;
}

}  // namespace otl::orf
