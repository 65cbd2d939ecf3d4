#include "otl/core/status.hpp"

namespace otl {

const char* to_string(Status status) noexcept {
  const auto i = static_cast<std::size_t>(status);
  return i < kStatusCount ? kStatusTable[i].name : "unknown_status";
}

}  // namespace otl
