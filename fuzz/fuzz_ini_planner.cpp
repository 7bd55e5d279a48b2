/// \file fuzz_ini_planner.cpp
/// \brief The MRPT .ini options of CSfgmpPathPlanner (section [planner]); options that load
/// validate, save and load back to the same text.

#include "fuzz_support.hpp"

#include "sfgmp/mrpt/CSfgmpPathPlanner.h"

#include <mrpt/config/CConfigFileMemory.h>

using namespace sfgmp;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::init();
  const std::string text(reinterpret_cast<const char*>(data), size);
  fuzz::expectNoCrash([&] {
    const ::mrpt::config::CConfigFileMemory ini(text);
    sfgmp::mrpt::CSfgmpPathPlanner::TOptions options;
    options.loadFromConfigFile(ini, "planner");
    options.validate();
    ::mrpt::config::CConfigFileMemory saved;
    options.saveToConfigFile(saved, "planner");
    sfgmp::mrpt::CSfgmpPathPlanner::TOptions again;
    again.loadFromConfigFile(saved, "planner");
    ::mrpt::config::CConfigFileMemory savedAgain;
    again.saveToConfigFile(savedAgain, "planner");
    fuzz::require(saved.getContent() == savedAgain.getContent(), "options save and load back");
  });
  return 0;
}
