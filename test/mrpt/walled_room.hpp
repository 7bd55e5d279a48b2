#pragma once
/// \file walled_room.hpp
/// \brief Fixture of the planner and navigation tests: a room with walls of known geometry.

#include "sfgmp/world.hpp"

namespace sfgmp::test {

/// \brief A 10 m x 6 m room, [0, 10] x [0, 6], with 10 cm walls inside its bounds, start (1, 3)
/// and goal (9, 3).
inline World<2> walledRoom() {
  World<2> w;
  w.bounds = {Vec<2>(0, 0), Vec<2>(10, 6)};
  w.boxes.push_back({Vec<2>(5, 0.05), Vec<2>(5, 0.05)});
  w.boxes.push_back({Vec<2>(5, 5.95), Vec<2>(5, 0.05)});
  w.boxes.push_back({Vec<2>(0.05, 3), Vec<2>(0.05, 3)});
  w.boxes.push_back({Vec<2>(9.95, 3), Vec<2>(0.05, 3)});
  w.start = Vec<2>(1, 3);
  w.goal = Vec<2>(9, 3);
  return w;
}

}  // namespace sfgmp::test
