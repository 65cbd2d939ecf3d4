// Built instead of kdtree_index.cpp when OTL_ENABLE_KDTREE is OFF (bare metal): the
// KD-tree method does not exist; configs asking for it fail validate().
#include "otl/cluster/kdtree_clusterer.hpp"

namespace otl::cluster {

bool kdtree_available() noexcept { return false; }

namespace detail {
Status kdtree_components(const float* /*xy*/, std::uint32_t /*count*/, float /*tolerance*/, const KdTreeScratch& /*scratch*/,
                         std::uint32_t* /*component*/, std::uint64_t& /*reported*/) noexcept {
  return Status::invalid_config;
}
}  // namespace detail

}  // namespace otl::cluster
