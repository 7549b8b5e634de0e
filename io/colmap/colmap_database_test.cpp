#include "io/colmap/colmap_database.h"

#include <gtest/gtest.h>
#include <sqlite3.h>

#include <cstdlib>
#include <fstream>

#include "io/core/error.h"
#include "tests/temp_dir.h"

namespace ulr {
namespace {

namespace fs = std::filesystem;

// The tables ReadColmapViewGraph reads, as COLMAP 3.8 creates them (src/base/database.cc).
void MakeDatabase(const fs::path& file, const std::string& extra_sql) {
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(file.c_str(), &db), SQLITE_OK);
  const std::string sql =
      "CREATE TABLE images (image_id INTEGER PRIMARY KEY AUTOINCREMENT NOT NULL, name TEXT NOT NULL UNIQUE, "
      "camera_id INTEGER NOT NULL);"
      "CREATE TABLE keypoints (image_id INTEGER PRIMARY KEY NOT NULL, rows INTEGER NOT NULL, cols INTEGER NOT NULL, "
      "data BLOB);"
      "CREATE TABLE two_view_geometries (pair_id INTEGER PRIMARY KEY NOT NULL, rows INTEGER NOT NULL, "
      "cols INTEGER NOT NULL, data BLOB, config INTEGER NOT NULL);"
      "CREATE TABLE matches (pair_id INTEGER PRIMARY KEY NOT NULL, rows INTEGER NOT NULL, cols INTEGER NOT NULL, "
      "data BLOB);"
      "INSERT INTO images VALUES (1, 'a.jpg', 1), (2, 'b.jpg', 1), (3, 'sub/c.jpg', 1);"
      "INSERT INTO keypoints VALUES (1, 700, 6, NULL), (2, 650, 6, NULL), (3, 12, 6, NULL);" + extra_sql;
  char* error = nullptr;
  ASSERT_EQ(sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &error), SQLITE_OK) << (error ? error : "");
  sqlite3_close(db);
}

uint64_t PairId(uint64_t a, uint64_t b) { return a * 2147483647ull + b; }

TEST(ColmapDatabase, PairIdsUnpackAsColmapPacksThem) {
  const ImagePairIds ids = ImagePairFromId(PairId(7, 123456));
  EXPECT_EQ(ids.image_id1, 7u);
  EXPECT_EQ(ids.image_id2, 123456u);
  const ImagePairIds big = ImagePairFromId(PairId(2147483646ull, 2147483646ull));  // COLMAP's largest ids
  EXPECT_EQ(big.image_id1, 2147483646u);
  EXPECT_EQ(big.image_id2, 2147483646u);
}

TEST(ColmapDatabase, ReadsFeatureCountsAndTheVerifiedPairs) {
  testkit::TempDir tmp;
  MakeDatabase(tmp / "database.db", "INSERT INTO two_view_geometries VALUES (" + std::to_string(PairId(1, 2)) +
                                        ", 240, 2, NULL, 2), (" + std::to_string(PairId(1, 3)) +
                                        ", 0, 2, NULL, 1), (" + std::to_string(PairId(2, 3)) + ", 31, 2, NULL, 3);");
  const ColmapViewGraph graph = ReadColmapViewGraph(tmp / "database.db");
  EXPECT_EQ(graph.features.at("a.jpg"), 700);
  EXPECT_EQ(graph.features.at("sub/c.jpg"), 12);
  ASSERT_EQ(graph.pairs.size(), 2u) << "a pair that failed verification (0 inliers) is no edge";
  EXPECT_EQ(graph.pairs[0].image1, "a.jpg");
  EXPECT_EQ(graph.pairs[0].image2, "b.jpg");
  EXPECT_EQ(graph.pairs[0].inliers, 240);
  EXPECT_EQ(graph.pairs[1].image1, "b.jpg");
  EXPECT_EQ(graph.pairs[1].image2, "sub/c.jpg");
}

TEST(ColmapDatabase, ClearingTheMatchesKeepsTheFeatures) {
  testkit::TempDir tmp;
  MakeDatabase(tmp / "database.db", "INSERT INTO two_view_geometries VALUES (" + std::to_string(PairId(1, 2)) +
                                        ", 240, 2, NULL, 2); INSERT INTO matches VALUES (" +
                                        std::to_string(PairId(1, 2)) + ", 300, 2, NULL);");
  ASSERT_EQ(ReadColmapViewGraph(tmp / "database.db").pairs.size(), 1u);
  ClearColmapMatches(tmp / "database.db");
  const ColmapViewGraph graph = ReadColmapViewGraph(tmp / "database.db");
  EXPECT_TRUE(graph.pairs.empty());
  EXPECT_EQ(graph.features.size(), 3u);
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open((tmp / "database.db").c_str(), &db), SQLITE_OK);
  int matches = -1;
  sqlite3_exec(db, "SELECT count(*) FROM matches", [](void* out, int, char** values, char**) {
    *static_cast<int*>(out) = std::atoi(values[0]);
    return 0;
  }, &matches, nullptr);
  sqlite3_close(db);
  EXPECT_EQ(matches, 0);
  EXPECT_THROW(ClearColmapMatches(tmp / "missing.db"), Error);
}

TEST(ColmapDatabase, WhatIsNotAColmapDatabaseIsNamed) {
  testkit::TempDir tmp;
  const auto error_of = [](const fs::path& file) -> std::string {
    try {
      ReadColmapViewGraph(file);
    } catch (const Error& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(error_of(tmp / "missing.db").find("missing.db: no such COLMAP database"), std::string::npos);
  std::ofstream(tmp / "text.db") << "this is not SQLite at all, just some text long enough to be a header";
  EXPECT_NE(error_of(tmp / "text.db").find("text.db"), std::string::npos) << error_of(tmp / "text.db");
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open((tmp / "empty.db").c_str(), &db), SQLITE_OK);
  sqlite3_exec(db, "CREATE TABLE other (x INTEGER);", nullptr, nullptr, nullptr);
  sqlite3_close(db);
  EXPECT_NE(error_of(tmp / "empty.db").find("empty.db: not a COLMAP database"), std::string::npos)
      << error_of(tmp / "empty.db");
  // A pair naming an image the images table lacks.
  MakeDatabase(tmp / "dangling.db", "INSERT INTO two_view_geometries VALUES (" + std::to_string(PairId(1, 9)) +
                                        ", 50, 2, NULL, 2);");
  EXPECT_NE(error_of(tmp / "dangling.db").find("image 9"), std::string::npos) << error_of(tmp / "dangling.db");
}

}  // namespace
}  // namespace ulr
