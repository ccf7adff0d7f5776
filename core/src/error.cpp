#include "mock3d/core/error.h"

namespace mock3d {

void fail(const std::string& where, const std::string& what) {
  throw Error(where.empty() ? what : where + ": " + what);
}

}  // namespace mock3d
