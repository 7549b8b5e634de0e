#include "io/colmap/colmap_database.h"

#include <memory>
#include <vector>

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

size_t KeepCoarsestFeatures(const fs::path& file, const std::map<std::string, int>& cap) {
  const Database db = Open(file, SQLITE_OPEN_READWRITE);
  const auto run = [&](const char* sql) {
    char* error = nullptr;
    if (sqlite3_exec(db.get(), sql, nullptr, nullptr, &error) != SQLITE_OK) {
      const std::string what = error ? error : "unknown error";
      sqlite3_free(error);
      ThrowIn(file, StrCat("cannot cut the features (not a COLMAP database?): ", what));
    }
  };
  struct Cut {
    int64_t image_id;
    int keep;
  };
  std::vector<Cut> cuts;
  ForEachRow(db.get(), file, "SELECT images.image_id, images.name, keypoints.rows FROM images JOIN keypoints "
                             "ON images.image_id = keypoints.image_id",
             [&](sqlite3_stmt* s) {
               const auto limit = cap.find(Text(s, 1));
               if (limit != cap.end() && limit->second > 0 && sqlite3_column_int(s, 2) > limit->second) {
                 cuts.push_back({sqlite3_column_int64(s, 0), limit->second});
               }
             });
  if (cuts.empty()) return 0;
  run("BEGIN");
  for (const char* table : {"keypoints", "descriptors"}) {
    for (const Cut& cut : cuts) {
      // The blob is rows x cols values (float32 keypoints, uint8 descriptors), row-major:
      // the last `keep` rows are a tail of it.
      sqlite3_stmt* raw = nullptr;
      const std::string select = StrCat("SELECT rows, cols, data FROM ", table, " WHERE image_id = ?");
      if (sqlite3_prepare_v2(db.get(), select.c_str(), -1, &raw, nullptr) != SQLITE_OK) {
        ThrowIn(file, StrCat("not a COLMAP database (", sqlite3_errmsg(db.get()), ")"));
      }
      Statement read(raw);
      sqlite3_bind_int64(read.get(), 1, cut.image_id);
      if (sqlite3_step(read.get()) != SQLITE_ROW) continue;
      const int64_t rows = sqlite3_column_int64(read.get(), 0), cols = sqlite3_column_int64(read.get(), 1);
      const int64_t bytes = sqlite3_column_bytes(read.get(), 2);
      if (rows <= cut.keep || rows <= 0 || cols <= 0 || bytes % (rows * cols) != 0) continue;
      const int64_t row_bytes = bytes / rows;
      const auto* data = static_cast<const unsigned char*>(sqlite3_column_blob(read.get(), 2));
      const std::vector<unsigned char> tail(data + (rows - cut.keep) * row_bytes, data + bytes);
      const std::string update = StrCat("UPDATE ", table, " SET rows = ?, data = ? WHERE image_id = ?");
      if (sqlite3_prepare_v2(db.get(), update.c_str(), -1, &raw, nullptr) != SQLITE_OK) {
        ThrowIn(file, StrCat("cannot cut the features: ", sqlite3_errmsg(db.get())));
      }
      Statement write(raw);
      sqlite3_bind_int64(write.get(), 1, cut.keep);
      sqlite3_bind_blob(write.get(), 2, tail.data(), static_cast<int>(tail.size()), SQLITE_TRANSIENT);
      sqlite3_bind_int64(write.get(), 3, cut.image_id);
      if (sqlite3_step(write.get()) != SQLITE_DONE) {
        ThrowIn(file, StrCat("cannot cut the features: ", sqlite3_errmsg(db.get())));
      }
    }
  }
  run("COMMIT");
  return cuts.size();
}

}  // namespace ulr
