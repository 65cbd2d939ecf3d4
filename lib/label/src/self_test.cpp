#include "otl/label/self_test.hpp"

namespace otl::label {

// First-commit stub: the real implementation follows.
std::uint32_t self_test() noexcept { return 0; }

}  // namespace otl::label
