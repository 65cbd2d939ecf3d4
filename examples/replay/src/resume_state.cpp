#include "otl/replay/resume_state.hpp"

#include <cmath>
#include <cstring>

#include "otl/core/byte_io.hpp"
#include "otl/core/crc32.hpp"

namespace otl::replay::detail {
namespace {

constexpr char kMagic[] = "OTLRESUME\n";
constexpr std::size_t kMagicBytes = sizeof(kMagic) - 1;
constexpr std::uint32_t kParts = 3;
constexpr double kMaxExactCount = 9007199254740992.0;  // 2^53: every integer below is a double

ConstByteSpan span_of(const std::string& s) {
  return ConstByteSpan(reinterpret_cast<const std::uint8_t*>(s.data()), s.size());
}
constexpr std::uint64_t kMaxCrc32 = 0xFFFFFFFFU;
ConstByteSpan span_of(const std::vector<std::uint8_t>& v) { return ConstByteSpan(v.data(), v.size()); }

bool is_count(const report::Json& v) {
  if (v.type() == report::Json::Type::unsigned_integer) return static_cast<double>(v.as_uint()) <= kMaxExactCount;
  if (v.type() == report::Json::Type::integer) return v.as_int() >= 0 && static_cast<double>(v.as_int()) <= kMaxExactCount;
  if (v.type() != report::Json::Type::real) return false;
  const double d = v.as_double();
  return std::isfinite(d) && d >= 0.0 && d <= kMaxExactCount && std::floor(d) == d;
}

bool is_score(const report::Json& v) {
  if (!v.is_number()) return false;
  const double d = v.as_double();
  return std::isfinite(d) && d >= 0.0 && d <= 1.0;
}

/// "DIR sequence S, N training frames A..B" of an identity (numbers compared as text, so
/// the integer types JSON parsing picks do not matter).
std::string describe(const report::Json& id) {
  const auto text = [&](const char* key) {
    const report::Json* v = id.find(key);
    if (v == nullptr) return std::string("?");
    std::string t = v->is_string() ? v->as_string() : report::to_json(*v);
    while (!t.empty() && t.back() == '\n') t.pop_back();
    return t;
  };
  return text("dir") + " sequence " + text("sequence") + ", " + text("train_frames") + " training frames " +
         text("first_frame") + ".." + text("last_frame");
}

bool fail(std::string& error, const std::string& what) {
  error = what;
  return false;
}

}  // namespace

std::vector<std::uint8_t> encode_resume_state(const ResumeState& state) {
  const std::string json = report::to_json(state.progress);
  const ConstByteSpan parts[kParts] = {span_of(json), span_of(state.checkpoint), span_of(state.teacher)};
  std::size_t size = kMagicBytes + 4 + 4 + 4;
  for (const ConstByteSpan& p : parts) size += 8 + p.size();
  std::vector<std::uint8_t> out(size);
  ByteWriter w(ByteSpan(out.data(), out.size()));
  w.write_bytes(ConstByteSpan(reinterpret_cast<const std::uint8_t*>(kMagic), kMagicBytes));
  w.write_u32(kResumeFormat);
  w.write_u32(kParts);
  for (const ConstByteSpan& p : parts) {
    w.write_u64(p.size());
    w.write_bytes(p);
  }
  w.write_u32(crc32(w.written()));
  return w.status() == Status::ok ? out : std::vector<std::uint8_t>();
}

bool decode_resume_state(const std::vector<std::uint8_t>& bytes, ResumeState& out, std::string& error) {
  if (bytes.size() < kMagicBytes + 12 || std::memcmp(bytes.data(), kMagic, kMagicBytes) != 0) {
    return fail(error, "not an otl replay resume file");
  }
  ByteReader r(ConstByteSpan(bytes.data() + kMagicBytes, bytes.size() - kMagicBytes));
  std::uint32_t format = 0, parts = 0;
  r.read_u32(format);
  if (format != kResumeFormat) {
    return fail(error, "resume format " + std::to_string(format) + (format < kResumeFormat ? " was written by an older" : " was written by a newer") +
                           " otl; this one reads format " + std::to_string(kResumeFormat) + " (start the run again)");
  }
  std::uint32_t stored_crc = 0;
  ByteReader(ConstByteSpan(bytes.data() + bytes.size() - 4, 4)).read_u32(stored_crc);
  if (crc32(ConstByteSpan(bytes.data(), bytes.size() - 4)) != stored_crc) return fail(error, "damaged (CRC mismatch)");
  r.read_u32(parts);
  if (parts != kParts) {
    return fail(error, "damaged (" + std::to_string(parts) + " parts, expected " + std::to_string(kParts) + ")");
  }
  std::vector<std::uint8_t> part[kParts];
  for (auto& p : part) {
    std::uint64_t size = 0;
    if (r.read_u64(size) != Status::ok || size > r.remaining()) return fail(error, "damaged (a part runs past the end)");
    p.resize(static_cast<std::size_t>(size));
    r.read_bytes(ByteSpan(p.data(), p.size()));
  }
  if (r.status() != Status::ok || r.remaining() != 4) return fail(error, "damaged (bytes after the last part)");
  std::string json_error;
  if (!report::parse_json(std::string(part[0].begin(), part[0].end()), out.progress, json_error)) {
    return fail(error, "damaged progress (" + json_error + ")");
  }
  out.checkpoint = std::move(part[1]);
  out.teacher = std::move(part[2]);
  return true;
}

std::uint64_t count_value(const report::Json& v) {
  if (v.type() == report::Json::Type::real) return static_cast<std::uint64_t>(v.as_double());
  return v.as_uint();
}

report::Json stream_mark_json(const StreamMark& mark) {
  return report::Json::object().set("bytes", mark.bytes).set("crc32", static_cast<std::uint64_t>(mark.crc32));
}

StreamMark stream_mark_of(const report::Json& progress, const std::string& output) {
  const report::Json& m = *progress.find("streams")->find(output);
  return StreamMark{count_value(*m.find("bytes")), static_cast<std::uint32_t>(count_value(*m.find("crc32")))};
}

report::Json identity_json(const ResumeIdentity& id) {
  report::Json j = report::Json::object();
  j.set("dir", id.dir).set("sequence", id.sequence).set("train_frames", id.train_frames);
  j.set("first_frame", id.first_frame).set("last_frame", id.last_frame).set("classes", id.classes);
  return j;
}

bool check_progress(const report::Json& p, const ResumeIdentity& expected, std::string& error) {
  const report::Json* version = p.find("version");
  if (version == nullptr || !is_count(*version) || count_value(*version) != kResumeFormat) {
    return fail(error, "progress version is not " + std::to_string(kResumeFormat));
  }
  const report::Json* identity = p.find("dataset");
  if (identity == nullptr || report::to_json(*identity) != report::to_json(identity_json(expected))) {
    return fail(error, "the state belongs to another dataset or split (saved: " +
                           (identity == nullptr ? std::string("none") : describe(*identity)) +
                           "; this run: " + describe(identity_json(expected)) + ")");
  }
  const report::Json* done = p.find("frames_done");
  if (done == nullptr || !is_count(*done) || count_value(*done) > expected.train_frames) {
    return fail(error, "frames_done is not an integer in [0, " + std::to_string(expected.train_frames) + "]");
  }
  const report::Json* streams = p.find("streams");
  if (streams == nullptr || !streams->is_object()) return fail(error, "no streams (the marks of samples.libsvm and tracks.txt)");
  for (const char* name : kStreamedOutputs) {
    const report::Json* m = streams->find(name);
    const report::Json* bytes = m != nullptr && m->is_object() ? m->find("bytes") : nullptr;
    const report::Json* crc = m != nullptr && m->is_object() ? m->find("crc32") : nullptr;
    if (bytes == nullptr || !is_count(*bytes) || crc == nullptr || !is_count(*crc) || count_value(*crc) > kMaxCrc32) {
      return fail(error, std::string("streams: ") + name + " needs bytes (an integer <= 2^53) and crc32 (< 2^32)");
    }
  }
  const report::Json* finished = p.find("finished");
  if (finished == nullptr || finished->type() != report::Json::Type::boolean) return fail(error, "no finished flag");
  const report::Json* preq = p.find("prequential");
  if (preq == nullptr || !preq->is_array() || preq->size() != expected.classes) {
    return fail(error, "prequential is not a " + std::to_string(expected.classes) + " x " +
                           std::to_string(expected.classes) + " matrix");
  }
  for (std::size_t t = 0; t < preq->size(); ++t) {
    const report::Json& row = preq->at(t);
    if (!row.is_array() || row.size() != expected.classes) return fail(error, "prequential row " + std::to_string(t) + " has the wrong size");
    for (std::size_t k = 0; k < row.size(); ++k) {
      if (!is_count(row.at(k))) return fail(error, "prequential count is not an integer <= 2^53");
    }
  }
  const report::Json* curve = p.find("curve");
  if (curve == nullptr || !curve->is_array()) return fail(error, "no learning curve");
  for (std::size_t i = 0; i < curve->size(); ++i) {
    const report::Json& c = curve->at(i);
    for (const char* key : {"frames", "samples", "teacher_samples"}) {
      const report::Json* v = c.find(key);
      if (v == nullptr || !is_count(*v)) return fail(error, std::string("curve point ") + std::to_string(i) + ": " + key + " is not a count");
    }
    if (count_value(*c.find("frames")) > count_value(*done)) {
      return fail(error, "curve point " + std::to_string(i) + " lies after frames_done");
    }
    for (const char* key : {"accuracy", "macro_f1", "teacher_accuracy", "teacher_macro_f1"}) {
      const report::Json* v = c.find(key);
      if (v == nullptr || !is_score(*v)) return fail(error, std::string("curve point ") + std::to_string(i) + ": " + key + " is not in [0, 1]");
    }
  }
  return true;
}

}  // namespace otl::replay::detail
