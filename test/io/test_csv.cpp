/// \file test_csv.cpp
/// \brief io's CSV: the splitter, pairs files and polylines (round trips, columns by name,
/// errors naming file and line).

#include "test_support.hpp"

#include "sfgmp/io/csv.hpp"
#include "sfgmp/random.hpp"

#include <gtest/gtest.h>

namespace sfgmp::io {
namespace {

namespace fs = std::filesystem;

void writeText(const fs::path& path, const std::string& text) {
  test::writeBytes(path.string(), text);
}

std::string readText(const fs::path& path) { return test::readBytes(path.string()); }

TEST(Csv, SplitsTrimsAndUnquotes) {
  std::vector<std::string> f;
  ASSERT_TRUE(splitCsv(" a , b\t,c\r", f));
  EXPECT_EQ(f, (std::vector<std::string>{"a", "b", "c"}));
  ASSERT_TRUE(splitCsv("1,,2,", f));
  EXPECT_EQ(f, (std::vector<std::string>{"1", "", "2", ""}));
  ASSERT_TRUE(splitCsv("\" x, \"\"y\"\" \",2", f));
  EXPECT_EQ(f, (std::vector<std::string>{" x, \"y\" ", "2"}));
  ASSERT_TRUE(splitCsv("", f));
  EXPECT_EQ(f, (std::vector<std::string>{""}));
  EXPECT_FALSE(splitCsv("\"open,1", f));
}

TEST(PairsFile, ReadsColumnsByNameAndIgnoresOthers) {
  const test::TempDir tmp;
  const fs::path dir = tmp.path();
  writeText(dir / "a.csv",
            "name,goal_y,start_x,goal_x,start_y\nfirst,2.5,1,3,-4\n\nsecond,0,0.125,-7,1e-3\n");
  EXPECT_EQ(pairsDimension((dir / "a.csv").string()), 2);
  const auto pairs = readPairs<2>((dir / "a.csv").string());
  ASSERT_EQ(pairs.size(), 2u);
  EXPECT_EQ(pairs[0].start, Vec<2>(1, -4));
  EXPECT_EQ(pairs[0].goal, Vec<2>(3, 2.5));
  EXPECT_EQ(pairs[1].start, Vec<2>(0.125, 1e-3));
  EXPECT_EQ(pairs[1].goal, Vec<2>(-7, 0));

  writeText(dir / "b.csv", "start_x,start_y,start_z,goal_x,goal_y,goal_z\n1,2,3,4,5,6\n");
  EXPECT_EQ(pairsDimension((dir / "b.csv").string()), 3);
  const auto p3 = readPairs<3>((dir / "b.csv").string());
  EXPECT_EQ(p3[0].goal, Vec<3>(4, 5, 6));
  EXPECT_THROW(readPairs<2>((dir / "b.csv").string()), std::runtime_error);

  // Round trip: shortest text that reads back exactly.
  std::vector<StartGoal<2>> many;
  Rng rng(4);
  for (int i = 0; i < 50; ++i)
    many.push_back({Vec<2>(rng.uniform(-30, 30), rng.uniform(-30, 30)),
                    Vec<2>(rng.uniform(-30, 30), 0.1 * i)});
  writePairs<2>(many, (dir / "c.csv").string());
  const auto back = readPairs<2>((dir / "c.csv").string());
  ASSERT_EQ(back.size(), many.size());
  for (std::size_t i = 0; i < many.size(); ++i) {
    EXPECT_EQ(back[i].start, many[i].start);
    EXPECT_EQ(back[i].goal, many[i].goal);
  }
  EXPECT_EQ(readText(dir / "c.csv").substr(0, 30), "start_x,start_y,goal_x,goal_y\n");
}

TEST(PairsFile, ErrorsNameFileAndLine) {
  const test::TempDir tmp;
  const fs::path dir = tmp.path();
  const auto expectError = [&](const std::string& text, const std::string& where) {
    writeText(dir / "p.csv", text);
    try {
      readPairs<2>((dir / "p.csv").string());
      ADD_FAILURE() << "no error for: " << text;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find((dir / "p.csv").string() + where), std::string::npos)
          << e.what();
    }
  };
  expectError("start_x,start_y,goal_x\n1,2,3\n", ":1:");
  expectError("start_x,start_y,goal_x,goal_y\n1,2,3,4\n1,2,x,4\n", ":3:");
  expectError("start_x,start_y,goal_x,goal_y\n1,2,3\n", ":2:");
  expectError("start_x,start_y,goal_x,goal_y\n1,2,nan,4\n", ":2:");
  expectError("start_x,start_y,goal_x,goal_y\n1,2,3,4,5\n", ":2:");
  expectError("start_x,start_y,goal_x,goal_y\n", ": no pairs");
  expectError("", ": cannot read");
  EXPECT_THROW(readPairs<2>((dir / "missing.csv").string()), std::runtime_error);
}

TEST(PolylineFile, RoundTripWithHeaderCommentsAndExtraColumns) {
  const test::TempDir tmp;
  PointSet<2> path(3, 2);
  path << 0.5, -1.25, 3.0, 4.0, 1e-3, 7.0;
  writePolyline<2>(path, tmp.file("p.csv"));
  EXPECT_EQ(readText(tmp.file("p.csv")).substr(0, 4), "x,y\n");
  EXPECT_EQ(readPolyline<2>(tmp.file("p.csv")), path);

  writeText(tmp.file("q.csv"), "# a comment\nx,y,z,t\n1,2,3,9\n\n 4 , 5 ,6,9\n");
  PointSet<3> q(2, 3);
  q << 1, 2, 3, 4, 5, 6;
  EXPECT_EQ(readPolyline<3>(tmp.file("q.csv")), q);
  PointSet<2> q2(2, 2);
  q2 << 1, 2, 4, 5;
  EXPECT_EQ(readPolyline<2>(tmp.file("q.csv")), q2);  // extra columns are ignored
}

TEST(PolylineFile, ErrorsNameFileAndLine) {
  const test::TempDir tmp;
  const auto expectError = [&](const std::string& text, const std::string& where) {
    writeText(tmp.file("p.csv"), text);
    try {
      readPolyline<2>(tmp.file("p.csv"));
      ADD_FAILURE() << "no error for: " << text;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(tmp.file("p.csv") + where), std::string::npos)
          << e.what();
    }
  };
  expectError("x,y\n1,2\n3\n", ":3: expected 2 coordinates");
  expectError("1,2\n3,nan\n", ":2: 'nan' is not a finite number");
  expectError("1,2\n3,4.5m\n", ":2: '4.5m' is not a finite number");
  expectError("x,y\n1,2\n", ": an initial path needs at least 2 vertices, got 1");
  EXPECT_THROW(readPolyline<2>(tmp.file("missing.csv")), std::runtime_error);
}

}  // namespace
}  // namespace sfgmp::io
