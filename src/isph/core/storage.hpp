#pragma once
// Storage rebuilt in full every step (neighbour lists, the PPE matrix): it grows with some headroom and
// without copying its old contents, which are about to be overwritten, so steady steps do not allocate
// and a growing step never holds the old and the new buffer at once.
#include <cstddef>
#include <vector>

namespace isph {

template <class T>
void resize_for_overwrite(std::vector<T>& v, std::size_t n) {
  if (n > v.capacity()) {
    std::vector<T>().swap(v);
    v.reserve(n + n / 16);
  }
  v.resize(n);
}

}  // namespace isph
