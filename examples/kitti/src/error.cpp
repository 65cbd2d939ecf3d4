#include "otl/kitti/error.hpp"

namespace otl::kitti {

Error error_at(const std::string& path, std::size_t line, const std::string& what) {
  if (line == 0) return Error{path + ": " + what};
  return Error{path + ":" + std::to_string(line) + ": " + what};
}

}  // namespace otl::kitti
