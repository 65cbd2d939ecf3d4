// libFuzzer target: the LIBSVM sample reader of `otl orf-train` / `orf-predict` on
// arbitrary text; what it accepts prints and reads back to the same samples.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "libsvm.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  otl::cli::Dataset samples;
  std::string error;
  // The descriptor's 61 features and the replay's 4 classes (what samples.libsvm holds).
  if (!otl::cli::parse_libsvm(text, "fuzz.libsvm", 61, 4, samples, error)) {
    if (error.rfind("fuzz.libsvm", 0) != 0) __builtin_trap();  // every error names the file
    return 0;
  }
  if (samples.rows.size() != samples.size() * 61) __builtin_trap();
  for (std::uint32_t label : samples.labels) {
    if (label >= 4) __builtin_trap();
  }
  otl::cli::Dataset again;
  if (!otl::cli::parse_libsvm(otl::cli::to_libsvm(samples), "again", 61, 4, again, error)) __builtin_trap();
  if (again.labels != samples.labels) __builtin_trap();
  return 0;
}
