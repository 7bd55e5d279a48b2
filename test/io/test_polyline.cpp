/// \file test_polyline.cpp
/// \brief Polyline CSV files: exact round trips in 2D and 3D, and every malformed line named.

#include "sfgmp/io/polyline.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <sstream>

namespace sfgmp::io {
namespace {

template <int D>
PointSet<D> read(const std::string& text) {
  std::istringstream in(text);
  return readPolyline<D>(in, "p.csv");
}

template <int D>
std::string errorOf(const std::string& text) {
  try {
    read<D>(text);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  ADD_FAILURE() << "no error for " << text;
  return {};
}

TEST(Polyline, RoundTripsExactly) {
  test::TempDir dir;
  PointSet<2> p(3, 2);
  p << 0.1, 1.0 / 3.0, -2.5e-7, 4, 1e10, -0.0;
  writePolyline<2>(p, dir.file("p.csv"));
  EXPECT_EQ(readPolyline<2>(dir.file("p.csv")), p);
  PointSet<3> q(2, 3);
  q << 0.7, 2, 2, 5.3, 2.0000000000000004, 2;
  writePolyline<3>(q, dir.file("q.csv"));
  EXPECT_EQ(readPolyline<3>(dir.file("q.csv")), q);
}

TEST(Polyline, HeaderCommentsAndBlankLinesAreOptional) {
  EXPECT_EQ(read<2>("# start\n\n1,2\n 3 , 4 \n").rows(), 2);
  EXPECT_EQ(read<2>("X,Y\n1,2\n3,4\n")(1, 1), 4);
}

TEST(Polyline, MalformedLinesAreNamed) {
  EXPECT_NE(errorOf<2>("x,y\n1,2\n3,4abc\n").find("p.csv:3: '4abc' is not a finite number"),
            std::string::npos);
  EXPECT_NE(errorOf<2>("1,2\n3,nan\n").find("p.csv:2:"), std::string::npos);
  EXPECT_NE(errorOf<2>("1,2,3\n4,5,6\n").find("p.csv:1: expected 2 coordinates, got 3"),
            std::string::npos);
  EXPECT_NE(errorOf<3>("1,2\n").find("expected 3 coordinates, got 2"), std::string::npos);
  EXPECT_NE(errorOf<2>("x,y\n1,2\n").find("at least 2 vertices, got 1"), std::string::npos);
  EXPECT_NE(errorOf<2>("1,2\nx,y\n").find("p.csv:2:"), std::string::npos);  // header only first
}

}  // namespace
}  // namespace sfgmp::io
