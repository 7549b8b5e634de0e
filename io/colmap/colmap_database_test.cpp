#include "io/colmap/colmap_database.h"

#include <gtest/gtest.h>
#include <sqlite3.h>

#include <cstdlib>
#include <fstream>
#include <vector>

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

// Features as COLMAP stores them: row r of image 1's keypoints holds r in every float,
// its descriptor r in every byte; 10 of each.
TEST(ColmapDatabase, AFeatureCapKeepsTheCoarsestRowsOfKeypointsAndDescriptors) {
  testkit::TempDir tmp;
  const fs::path file = tmp / "database.db";
  MakeDatabase(file, "CREATE TABLE descriptors (image_id INTEGER PRIMARY KEY NOT NULL, rows INTEGER NOT NULL, "
                     "cols INTEGER NOT NULL, data BLOB);");
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(file.c_str(), &db), SQLITE_OK);
  std::vector<float> keypoints;
  std::vector<unsigned char> descriptors;
  for (int r = 0; r < 10; ++r) {
    keypoints.insert(keypoints.end(), 6, static_cast<float>(r));
    descriptors.insert(descriptors.end(), 128, static_cast<unsigned char>(r));
  }
  const auto put = [&](const char* sql, const void* data, int bytes) {
    sqlite3_stmt* statement = nullptr;
    ASSERT_EQ(sqlite3_prepare_v2(db, sql, -1, &statement, nullptr), SQLITE_OK);
    sqlite3_bind_blob(statement, 1, data, bytes, SQLITE_TRANSIENT);
    ASSERT_EQ(sqlite3_step(statement), SQLITE_DONE);
    sqlite3_finalize(statement);
  };
  sqlite3_exec(db, "DELETE FROM keypoints", nullptr, nullptr, nullptr);
  for (const int id : {1, 2}) {
    put(("INSERT INTO keypoints VALUES (" + std::to_string(id) + ", 10, 6, ?)").c_str(), keypoints.data(),
        static_cast<int>(keypoints.size() * sizeof(float)));
    put(("INSERT INTO descriptors VALUES (" + std::to_string(id) + ", 10, 128, ?)").c_str(), descriptors.data(),
        static_cast<int>(descriptors.size()));
  }
  sqlite3_close(db);

  EXPECT_EQ(KeepCoarsestFeatures(file, {{"a.jpg", 4}, {"b.jpg", 20}}), 1u) << "b.jpg is within its cap";
  EXPECT_EQ(ReadColmapViewGraph(file).features.at("a.jpg"), 4);
  EXPECT_EQ(ReadColmapViewGraph(file).features.at("b.jpg"), 10);
  ASSERT_EQ(sqlite3_open(file.c_str(), &db), SQLITE_OK);
  sqlite3_stmt* statement = nullptr;
  ASSERT_EQ(sqlite3_prepare_v2(db, "SELECT k.rows, k.data, d.rows, d.data FROM keypoints k JOIN descriptors d "
                                   "ON k.image_id = d.image_id WHERE k.image_id = 1",
                               -1, &statement, nullptr),
            SQLITE_OK);
  ASSERT_EQ(sqlite3_step(statement), SQLITE_ROW);
  EXPECT_EQ(sqlite3_column_int(statement, 0), 4);
  EXPECT_EQ(sqlite3_column_int(statement, 2), 4);
  ASSERT_EQ(sqlite3_column_bytes(statement, 1), static_cast<int>(4 * 6 * sizeof(float)));
  ASSERT_EQ(sqlite3_column_bytes(statement, 3), 4 * 128);
  const auto* kept = static_cast<const float*>(sqlite3_column_blob(statement, 1));
  const auto* kept_descriptors = static_cast<const unsigned char*>(sqlite3_column_blob(statement, 3));
  for (int r = 0; r < 4; ++r) {
    EXPECT_EQ(kept[6 * r], static_cast<float>(6 + r)) << "the last rows: the coarsest scale levels";
    EXPECT_EQ(kept_descriptors[128 * r + 127], 6 + r);
  }
  sqlite3_finalize(statement);
  sqlite3_close(db);
  EXPECT_EQ(KeepCoarsestFeatures(file, {{"a.jpg", 4}}), 0u) << "nothing more to cut";
  EXPECT_THROW(KeepCoarsestFeatures(tmp / "missing.db", {{"a.jpg", 4}}), Error);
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
