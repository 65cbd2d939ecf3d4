#include "otl/core/status.hpp"

namespace otl {

const char* to_string(Status status) noexcept {
  switch (status) {
    case Status::ok: return "ok";
    case Status::capacity_exceeded: return "capacity_exceeded";
    case Status::invalid_argument: return "invalid_argument";
    case Status::invalid_config: return "invalid_config";
    case Status::not_initialized: return "not_initialized";
    case Status::non_finite_input: return "non_finite_input";
    case Status::out_of_bounds: return "out_of_bounds";
    case Status::truncated: return "truncated";
    case Status::bad_magic: return "bad_magic";
    case Status::unsupported_version: return "unsupported_version";
    case Status::checksum_mismatch: return "checksum_mismatch";
    case Status::corrupt_data: return "corrupt_data";
    case Status::time_not_increasing: return "time_not_increasing";
    case Status::numerical_failure: return "numerical_failure";
    case Status::empty_input: return "empty_input";
    case Status::not_found: return "not_found";
  }
  return "unknown_status";
}

}  // namespace otl
