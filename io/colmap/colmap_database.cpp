#include "io/colmap/colmap_database.h"

#include <memory>

#include <sqlite3.h>

#include "io/core/error.h"

namespace ulr {
namespace fs = std::filesystem;
namespace {

// COLMAP's kMaxNumImages: pair ids are id1 * this + id2.
constexpr uint64_t kPairIdBase = 2147483647;

struct CloseDatabase {
  void operator()(sqlite3* db) const { sqlite3_close(db); }
};
struct FinalizeStatement {
  void operator()(sqlite3_stmt* statement) const { sqlite3_finalize(statement); }
};
using Database = std::unique_ptr<sqlite3, CloseDatabase>;
using Statement = std::unique_ptr<sqlite3_stmt, FinalizeStatement>;

Database Open(const fs::path& file, int flags = SQLITE_OPEN_READONLY) {
  if (!fs::is_regular_file(file)) ThrowIn(file, "no such COLMAP database");
  sqlite3* raw = nullptr;
  const int rc = sqlite3_open_v2(file.c_str(), &raw, flags, nullptr);
  Database db(raw);
  if (rc != SQLITE_OK) ThrowIn(file, StrCat("cannot open as SQLite: ", raw ? sqlite3_errmsg(raw) : "out of memory"));
  return db;
}

// Runs `sql`, calling row(statement) for each result row.
template <typename Row>
void ForEachRow(sqlite3* db, const fs::path& file, const char* sql, const Row& row) {
  sqlite3_stmt* raw = nullptr;
  if (sqlite3_prepare_v2(db, sql, -1, &raw, nullptr) != SQLITE_OK) {
    ThrowIn(file, StrCat("not a COLMAP database (", sqlite3_errmsg(db), ")"));
  }
  Statement statement(raw);
  int rc = SQLITE_ROW;
  while ((rc = sqlite3_step(statement.get())) == SQLITE_ROW) row(statement.get());
  if (rc != SQLITE_DONE) ThrowIn(file, StrCat("cannot read the database: ", sqlite3_errmsg(db)));
}

std::string Text(sqlite3_stmt* statement, int column) {
  const unsigned char* text = sqlite3_column_text(statement, column);
  return text ? reinterpret_cast<const char*>(text) : "";
}

}  // namespace

ImagePairIds ImagePairFromId(uint64_t pair_id) {
  return {static_cast<uint32_t>(pair_id / kPairIdBase), static_cast<uint32_t>(pair_id % kPairIdBase)};
}

std::map<std::string, ColmapDatabaseImage> ReadColmapDatabaseImages(const fs::path& file) {
  const Database db = Open(file);
  std::map<std::string, ColmapDatabaseImage> images;
  ForEachRow(db.get(), file, "SELECT image_id, camera_id, name FROM images", [&](sqlite3_stmt* s) {
    images[Text(s, 2)] = {static_cast<uint32_t>(sqlite3_column_int64(s, 0)),
                          static_cast<uint32_t>(sqlite3_column_int64(s, 1))};
  });
  return images;
}

ColmapViewGraph ReadColmapViewGraph(const fs::path& file) {
  const Database db = Open(file);
  std::map<int64_t, std::string> names;
  ForEachRow(db.get(), file, "SELECT image_id, name FROM images", [&](sqlite3_stmt* s) {
    names[sqlite3_column_int64(s, 0)] = Text(s, 1);
  });
  ColmapViewGraph graph;
  ForEachRow(db.get(), file, "SELECT image_id, rows FROM keypoints", [&](sqlite3_stmt* s) {
    const auto name = names.find(sqlite3_column_int64(s, 0));
    if (name != names.end()) graph.features[name->second] = sqlite3_column_int(s, 1);
  });
  ForEachRow(db.get(), file, "SELECT pair_id, rows FROM two_view_geometries WHERE rows > 0", [&](sqlite3_stmt* s) {
    const ImagePairIds ids = ImagePairFromId(static_cast<uint64_t>(sqlite3_column_int64(s, 0)));
    const auto a = names.find(ids.image_id1), b = names.find(ids.image_id2);
    if (a == names.end() || b == names.end()) {
      ThrowIn(file, StrCat("two_view_geometries names image ", a == names.end() ? ids.image_id1 : ids.image_id2,
                           ", which is not in its images table"));
    }
    graph.pairs.push_back({a->second, b->second, sqlite3_column_int(s, 1)});
  });
  return graph;
}

void ClearColmapMatches(const fs::path& file) {
  const Database db = Open(file, SQLITE_OPEN_READWRITE);
  char* error = nullptr;
  if (sqlite3_exec(db.get(), "BEGIN; DELETE FROM matches; DELETE FROM two_view_geometries; COMMIT;", nullptr,
                   nullptr, &error) != SQLITE_OK) {
    const std::string what = error ? error : "unknown error";
    sqlite3_free(error);
    ThrowIn(file, StrCat("cannot clear the matches (not a COLMAP database?): ", what));
  }
}

}  // namespace ulr
