#pragma once
// ArenaOwned<T>: an otl object (Pipeline, Forest, Tracker, Annotator...) together with the
// arena buffer it lives in, for host code and tests: the buffer is heap memory taken once,
// sized by T::required_bytes(config).  On an ECU the buffer is a static array instead.

#include <cstddef>
#include <memory>

#include "otl/core/arena.hpp"
#include "otl/core/status.hpp"

namespace otl::posix {

template <class T>
struct ArenaOwned {
  /// T::required_bytes(config) bytes, then object.init(config, arena, extra...).
  template <class Config, class... Extra>
  explicit ArenaOwned(const Config& config, Extra... extra)
      : bytes(T::required_bytes(config)), buffer(new unsigned char[bytes]), arena(buffer.get(), bytes) {
    status = object.init(config, arena, extra...);
  }
  ArenaOwned(const ArenaOwned&) = delete;
  ArenaOwned& operator=(const ArenaOwned&) = delete;

  std::size_t bytes;
  std::unique_ptr<unsigned char[]> buffer;
  Arena arena;
  T object;
  Status status = Status::not_initialized;  ///< of init()
};

}  // namespace otl::posix
