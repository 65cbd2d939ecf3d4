// Compact model and checkpoint through caller buffers; otl_model: a compact model opened
// in place for prediction.

#include <cstddef>
#include <cstdint>
#include <new>

#include "capi_internal.hpp"
#include "otl/core/span.hpp"
#include "otl/orf/format_version.hpp"

namespace otl::capi {
namespace {

static_assert(alignof(otl_model) <= OTL_MODEL_ALIGNMENT, "OTL_MODEL_ALIGNMENT too small for the model handle");

/// The checks every writer shares, then write(out, written) when out holds `needed` bytes.
template <class Write>
otl_status write_into(void* out, std::size_t capacity, std::size_t needed, std::size_t* written, Write write) noexcept {
  if (written == nullptr) return OTL_NULL_POINTER;
  *written = 0;
  if (out == nullptr) return OTL_NULL_POINTER;
  if (capacity < needed) return OTL_BUFFER_TOO_SMALL;
  return to_c(write(ByteSpan(static_cast<std::uint8_t*>(out), capacity), *written));
}

otl_status check_model(const otl_model* m) noexcept {
  if (m == nullptr) return OTL_NULL_POINTER;
  if (reinterpret_cast<std::uintptr_t>(m) % OTL_MODEL_ALIGNMENT != 0) return OTL_MISALIGNED;
  if (m->magic != kModelMagic || !m->model.is_open()) return OTL_NOT_INITIALIZED;
  return OTL_OK;
}

/// The C view of a model file's header (orf::identify_model_file, content_fingerprint).
otl_status identify(ConstByteSpan bytes, otl_file_info* out) noexcept {
  if (out == nullptr) return OTL_NULL_POINTER;
  *out = otl_file_info{};
  const orf::FileFormat f = orf::identify_model_file(bytes);
  if (f.kind == orf::ModelFileKind::unknown) return bytes.size() < orf::kReleaseStampAt ? OTL_TRUNCATED : OTL_BAD_MAGIC;
  out->kind = f.kind == orf::ModelFileKind::checkpoint ? OTL_FILE_CHECKPOINT : OTL_FILE_COMPACT_MODEL;
  out->format_version = f.version;
  out->writer_major = f.writer.major;
  out->writer_minor = f.writer.minor;
  out->writer_patch = f.writer.patch;
  out->content_fingerprint = orf::content_fingerprint(bytes);
  return OTL_OK;
}

}  // namespace
}  // namespace otl::capi

using namespace otl;  // NOLINT: the extern "C" bodies below speak the library's types
using otl::capi::check_handle;
using otl::capi::to_c;

extern "C" {

otl_status otl_pipeline_model_bytes(const otl_pipeline* p, size_t* bytes) {
  const otl_status handle = check_handle(p);
  if (handle != OTL_OK) return handle;
  if (bytes == nullptr) return OTL_NULL_POINTER;
  *bytes = p->pipeline.compact_model_bytes();
  return OTL_OK;
}

otl_status otl_pipeline_save_model(const otl_pipeline* p, void* out, size_t capacity, size_t* written) {
  const otl_status handle = check_handle(p);
  if (handle != OTL_OK) return handle;
  return capi::write_into(out, capacity, p->pipeline.compact_model_bytes(), written,
                          [p](ByteSpan span, std::size_t& n) { return p->pipeline.write_compact_model(span, n); });
}

otl_status otl_pipeline_checkpoint_bytes(const otl_pipeline* p, size_t* bytes) {
  const otl_status handle = check_handle(p);
  if (handle != OTL_OK) return handle;
  if (bytes == nullptr) return OTL_NULL_POINTER;
  *bytes = p->pipeline.checkpoint_bytes();
  return OTL_OK;
}

otl_status otl_pipeline_save_checkpoint(const otl_pipeline* p, void* out, size_t capacity, size_t* written) {
  const otl_status handle = check_handle(p);
  if (handle != OTL_OK) return handle;
  return capi::write_into(out, capacity, p->pipeline.checkpoint_bytes(), written,
                          [p](ByteSpan span, std::size_t& n) { return p->pipeline.write_checkpoint(span, n); });
}

otl_status otl_pipeline_load_checkpoint(otl_pipeline* p, const void* data, size_t size) {
  const otl_status handle = check_handle(p);
  if (handle != OTL_OK) return handle;
  if (data == nullptr) return OTL_NULL_POINTER;
  return to_c(p->pipeline.restore_checkpoint(ConstByteSpan(static_cast<const std::uint8_t*>(data), size)));
}

size_t otl_model_required_bytes(void) { return sizeof(otl_model); }

otl_status otl_model_open(void* buffer, size_t size, const void* model, size_t model_bytes, otl_model** out) {
  if (out == nullptr) return OTL_NULL_POINTER;
  *out = nullptr;
  if (buffer == nullptr || model == nullptr) return OTL_NULL_POINTER;
  if (reinterpret_cast<std::uintptr_t>(buffer) % OTL_MODEL_ALIGNMENT != 0) return OTL_MISALIGNED;
  if (size < sizeof(otl_model)) return OTL_BUFFER_TOO_SMALL;
  otl_model* m = ::new (buffer) otl_model();
  const Status s = m->model.open(ConstByteSpan(static_cast<const std::uint8_t*>(model), model_bytes));
  if (s != Status::ok) return to_c(s);
  m->magic = capi::kModelMagic;
  *out = m;
  return OTL_OK;
}

otl_status otl_model_predict(const otl_model* m, const float* features, uint32_t feature_count, float* distribution,
                             uint32_t capacity, int32_t* class_id) {
  const otl_status handle = capi::check_model(m);
  if (handle != OTL_OK) return handle;
  if (features == nullptr || distribution == nullptr || class_id == nullptr) return OTL_NULL_POINTER;
  if (reinterpret_cast<std::uintptr_t>(features) % alignof(float) != 0 ||
      reinterpret_cast<std::uintptr_t>(distribution) % alignof(float) != 0) {
    return OTL_MISALIGNED;
  }
  if (capacity < m->model.num_classes()) return OTL_BUFFER_TOO_SMALL;
  if (feature_count != m->model.num_features()) return OTL_INVALID_ARGUMENT;
  std::uint32_t label = 0;
  const Status s = m->model.predict(Span<const float>(features, feature_count), Span<float>(distribution, capacity), label);
  if (s != Status::ok) return to_c(s);
  *class_id = static_cast<std::int32_t>(label);
  return OTL_OK;
}

otl_status otl_identify_file(const void* data, size_t size, otl_file_info* out) {
  if (data == nullptr) {
    if (out != nullptr) *out = otl_file_info{};
    return OTL_NULL_POINTER;
  }
  return capi::identify(ConstByteSpan(static_cast<const std::uint8_t*>(data), size), out);
}

otl_status otl_model_info(const otl_model* m, otl_file_info* out) {
  const otl_status handle = capi::check_model(m);
  if (handle != OTL_OK) return handle;
  return capi::identify(m->model.bytes(), out);
}

}  // extern "C"
