#include "io/text_file.h"

#include <unistd.h>

#include <fstream>
#include <system_error>

#include "io/error.h"

namespace ulr {

void WriteTextFile(const std::filesystem::path& path, std::string_view text) {
  const std::filesystem::path partial =
      path.parent_path() / StrCat(".", path.filename().string(), ".partial-", ::getpid());
  std::error_code ec;
  {
    std::ofstream out(partial, std::ios::binary);
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
    if (!out) {
      out.close();
      std::filesystem::remove(partial, ec);
      ThrowIn(path, "cannot write");
    }
  }
  std::filesystem::rename(partial, path, ec);
  if (ec) {
    std::filesystem::remove(partial, ec);
    ThrowIn(path, "cannot move the written file into place");
  }
}

}  // namespace ulr
