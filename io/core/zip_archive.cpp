#include "io/core/zip_archive.h"

#include <zip.h>

#include <algorithm>
#include <sstream>

#include "io/core/error.h"
#include "io/core/memory.h"

namespace ulr {

struct ZipArchive::State {
  std::string bytes;        // the archive itself when read from memory (libzip reads it in place)
  zip_t* archive = nullptr;
  ~State() {
    if (archive) zip_discard(archive);  // read only: nothing to write back
  }
};

ZipArchive::ZipArchive(std::unique_ptr<State> state, std::string name, std::shared_ptr<Budget> budget)
    : state_(std::move(state)), name_(std::move(name)), budget_(std::move(budget)) {}

uint64_t ZipArchive::DefaultBudgetBytes() { return std::max<uint64_t>(PhysicalMemoryBytes() / 4, uint64_t{256} << 20); }

uint64_t ZipArchive::BudgetLeft() const { return budget_->left; }

void ZipArchive::LimitBudget(uint64_t bytes) { budget_->left = std::min(budget_->left, bytes); }
ZipArchive::~ZipArchive() = default;
ZipArchive::ZipArchive(ZipArchive&&) noexcept = default;
ZipArchive& ZipArchive::operator=(ZipArchive&&) noexcept = default;

ZipArchive ZipArchive::Open(const std::filesystem::path& file, const ZipArchive* outer) {
  if (!std::filesystem::is_regular_file(file)) ThrowIn(file, "no such file");
  int error = 0;
  auto state = std::make_unique<State>();
  state->archive = zip_open(file.c_str(), ZIP_RDONLY, &error);  // PhotoScan's own archives fail ZIP_CHECKCONS
  if (!state->archive) {
    zip_error_t e;
    zip_error_init_with_code(&e, error);
    const std::string why = zip_error_strerror(&e);
    zip_error_fini(&e);
    ThrowIn(file, StrCat("not a readable zip archive (", why, ")"));
  }
  return ZipArchive(std::move(state), file.string(),
                    outer ? outer->budget_ : std::make_shared<Budget>(Budget{DefaultBudgetBytes()}));
}

ZipArchive ZipArchive::FromBytes(std::string bytes, const std::string& name, const ZipArchive* outer) {
  auto state = std::make_unique<State>();
  state->bytes = std::move(bytes);
  zip_error_t error;
  zip_error_init(&error);
  zip_source_t* source = zip_source_buffer_create(state->bytes.data(), state->bytes.size(), 0, &error);
  if (source) state->archive = zip_open_from_source(source, ZIP_RDONLY, &error);
  if (!state->archive) {
    const std::string why = zip_error_strerror(&error);
    if (source) zip_source_free(source);
    zip_error_fini(&error);
    throw Error(StrCat(name, ": not a readable zip archive (", why, ")"));
  }
  zip_error_fini(&error);
  return ZipArchive(std::move(state), name,
                    outer ? outer->budget_ : std::make_shared<Budget>(Budget{DefaultBudgetBytes()}));
}

std::vector<std::string> ZipArchive::Names() const {
  std::vector<std::string> names;
  const zip_int64_t count = zip_get_num_entries(state_->archive, 0);
  for (zip_int64_t i = 0; i < count; ++i) {
    if (const char* n = zip_get_name(state_->archive, static_cast<zip_uint64_t>(i), 0)) names.emplace_back(n);
  }
  return names;
}

bool ZipArchive::Has(const std::string& member) const {
  return zip_name_locate(state_->archive, member.c_str(), 0) >= 0;
}

bool IsSafeMemberName(const std::string& member) {
  if (member.empty() || member.front() == '/' || member.find('\\') != std::string::npos ||
      member.find(':') != std::string::npos) {
    return false;
  }
  std::stringstream parts(member);
  for (std::string part; std::getline(parts, part, '/');) {
    if (part.empty() || part == "..") return false;
  }
  return true;
}

std::string ZipArchive::Read(const std::string& member, uint64_t max_bytes) const {
  if (!IsSafeMemberName(member)) {
    throw Error(StrCat(name_, ": refusing member '", member, "' (absolute, '..' or backslash path)"));
  }
  zip_stat_t stat;
  zip_stat_init(&stat);
  if (zip_stat(state_->archive, member.c_str(), 0, &stat) != 0) {
    throw Error(StrCat(name_, ": has no member '", member, "'"));
  }
  if (!(stat.valid & ZIP_STAT_SIZE) || stat.size > max_bytes) {
    throw Error(StrCat(name_, ": member '", member, "' inflates to ", stat.size, " bytes, over the limit of ",
                       max_bytes));
  }
  if (stat.size > budget_->left) {
    throw Error(StrCat(name_, ": member '", member, "' inflates to ", stat.size, " bytes, more than the ",
                       budget_->left, " left of what this archive and those inside it may inflate together (",
                       DefaultBudgetBytes(), " bytes: a quarter of this machine's memory)"));
  }
  budget_->left -= stat.size;
  zip_file_t* file = zip_fopen(state_->archive, member.c_str(), 0);
  if (!file) throw Error(StrCat(name_, ": cannot open member '", member, "'"));
  std::string bytes(stat.size, '\0');
  zip_int64_t got = 0;
  while (static_cast<zip_uint64_t>(got) < stat.size) {
    const zip_int64_t n = zip_fread(file, bytes.data() + got, stat.size - static_cast<zip_uint64_t>(got));
    if (n <= 0) break;
    got += n;
  }
  // One more byte than stated means the header lied: a bomb or a corrupt archive.
  char extra;
  const bool overlong = zip_fread(file, &extra, 1) > 0;
  zip_fclose(file);
  if (static_cast<zip_uint64_t>(got) != stat.size || overlong) {
    throw Error(StrCat(name_, ": member '", member, "' is corrupt (its size does not match its header)"));
  }
  return bytes;
}

}  // namespace ulr
