#include "io/core/paths.h"

namespace ulr {

namespace fs = std::filesystem;

bool IsInsideFolder(const fs::path& inner, const fs::path& outer) {
  std::error_code ec;
  const fs::path in = fs::weakly_canonical(fs::absolute(inner), ec);
  if (ec) return false;
  const fs::path out = fs::weakly_canonical(fs::absolute(outer), ec);
  if (ec) return false;
  auto i = in.begin();
  for (auto o = out.begin(); o != out.end(); ++o, ++i) {
    if (o->empty()) continue;  // a trailing separator
    if (i == in.end() || *i != *o) return false;
  }
  return true;
}

}  // namespace ulr
