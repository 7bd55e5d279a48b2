/// \file fuzz_ini_hilbert_map.cpp
/// \brief The MRPT .ini definition of a CHilbertMap (sections MAP_hilbertMap_00_creationOpts,
/// _insertOpts, _likelihoodOpts, _renderOpts), then the map it defines.

#include "fuzz_support.hpp"

#include "sfgmp/mrpt/CHilbertMap.h"

#include <mrpt/config/CConfigFileMemory.h>

using namespace sfgmp;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::init();
  const std::string text(reinterpret_cast<const char*>(data), size);
  fuzz::expectNoCrash([&] {
    const ::mrpt::config::CConfigFileMemory ini(text);
    sfgmp::mrpt::CHilbertMap::TMapDefinition definition;
    definition.loadFromConfigFile(ini, "MAP_hilbertMap_00");
    std::unique_ptr<sfgmp::mrpt::CHilbertMap> map(sfgmp::mrpt::CHilbertMap::CreateFromMapDefinition(definition));
    fuzz::require(map != nullptr, "a map from a definition that loads");
    const double p = map->occupancy(0.5 * (definition.min_x + definition.max_x),
                                    0.5 * (definition.min_y + definition.max_y));
    fuzz::require(p >= 0 && p <= 1, "occupancy in [0, 1]");
  });
  return 0;
}
