/// \file CHilbertMap_options.cpp
/// \brief sfgmp::mrpt::CHilbertMap's options (insertion, likelihood, rendering) and its map
/// definition: .ini load / save / dump, validation.

#include "config_fields.hpp"
#include "sfgmp/mrpt/CHilbertMap.h"

#include <mrpt/config/CConfigFileBase.h>

#include <ostream>
#include <string>

namespace sfgmp::mrpt {
namespace {

using ::mrpt::config::CConfigFileBase;
using namespace detail;  // strict .ini readers

void loadHilbertOptions(const CConfigFileBase& s, const std::string& sec, HilbertMapOptions& o) {
  // The kind of features picks the defaults of the other keys (HilbertMapOptions::defaultsFor).
  const std::string kind = iniValue(s, sec, "features");
  if (!kind.empty()) {
    FeatureKind k = FeatureKind::Sparse;
    fromText(kind, k, where(sec, "features"));
    if (k != o.features) o = HilbertMapOptions::defaultsFor(k);
  }
  loadFields(s, sec, o, {"features"});
  inSection(sec, [&] { o.validate(); });
}

}  // namespace

// ============================== TInsertionOptions ==============================

void CHilbertMap::TInsertionOptions::loadFromConfigFile(const CConfigFileBase& s,
                                                        const std::string& sec) {
  loadFields(s, sec, *this);
}

void CHilbertMap::TInsertionOptions::saveToConfigFile(CConfigFileBase& t,
                                                      const std::string& sec) const {
  saveFields(t, sec, *this);
}

void CHilbertMap::TInsertionOptions::dumpToTextStream(std::ostream& out) const {
  out << "\n----------- [CHilbertMap::TInsertionOptions] ------------\n\n";
  dumpFields(out, *this);
}

void CHilbertMap::TInsertionOptions::validate() const { validateFields(*this); }

ScanSamplingOptions CHilbertMap::TInsertionOptions::sampling(std::int64_t k) const {
  ScanSamplingOptions s = *this;
  s.seed = seed + static_cast<std::uint64_t>(k);
  return s;
}

// ============================== TLikelihoodOptions ==============================

void CHilbertMap::TLikelihoodOptions::loadFromConfigFile(const CConfigFileBase& s,
                                                         const std::string& sec) {
  loadFields(s, sec, *this);
  inSection(sec, [&] { validate(); });
}

void CHilbertMap::TLikelihoodOptions::saveToConfigFile(CConfigFileBase& t,
                                                       const std::string& sec) const {
  saveFields(t, sec, *this);
}

void CHilbertMap::TLikelihoodOptions::dumpToTextStream(std::ostream& out) const {
  out << "\n----------- [CHilbertMap::TLikelihoodOptions] ------------\n\n";
  dumpFields(out, *this);
}

void CHilbertMap::TLikelihoodOptions::validate() const {
  validateFields(*this);
  boundary.validate();  // its cross-field check
}

// ============================== TRenderOptions ==============================

void CHilbertMap::TRenderOptions::loadFromConfigFile(const CConfigFileBase& s,
                                                     const std::string& sec) {
  loadFields(s, sec, *this);
}

void CHilbertMap::TRenderOptions::saveToConfigFile(CConfigFileBase& t,
                                                   const std::string& sec) const {
  saveFields(t, sec, *this);
}

void CHilbertMap::TRenderOptions::dumpToTextStream(std::ostream& out) const {
  out << "\n----------- [CHilbertMap::TRenderOptions] ------------\n\n";
  dumpFields(out, *this);
}

void CHilbertMap::TRenderOptions::validate() const { validateFields(*this); }

// ============================== map definition (.ini) ==============================

CHilbertMap::TMapDefinition::TMapDefinition() = default;

void CHilbertMap::TMapDefinition::loadFromConfigFile_map_specific(
    const CConfigFileBase& source, const std::string& prefix) {
  const std::string creation = prefix + "_creationOpts";
  min_x = readDouble(source, creation, "min_x", min_x);
  max_x = readDouble(source, creation, "max_x", max_x);
  min_y = readDouble(source, creation, "min_y", min_y);
  max_y = readDouble(source, creation, "max_y", max_y);
  if (!(min_x < max_x) || !(min_y < max_y))
    throw InvalidArgument("[" + creation + "] the extent must satisfy min_x < max_x and " +
                          "min_y < max_y, got x [" + std::to_string(min_x) + ", " +
                          std::to_string(max_x) + "], y [" + std::to_string(min_y) + ", " +
                          std::to_string(max_y) + "]");
  loadHilbertOptions(source, creation, hilbertOptions);
  insertionOpts.loadFromConfigFile(source, prefix + "_insertOpts");
  likelihoodOpts.loadFromConfigFile(source, prefix + "_likelihoodOpts");
  renderOpts.loadFromConfigFile(source, prefix + "_renderOpts");
}

void CHilbertMap::TMapDefinition::dumpToTextStream_map_specific(std::ostream& out) const {
  out << "min_x                                   = " << min_x << "\n"
      << "max_x                                   = " << max_x << "\n"
      << "min_y                                   = " << min_y << "\n"
      << "max_y                                   = " << max_y << "\n";
  dumpFields(out, hilbertOptions);
  insertionOpts.dumpToTextStream(out);
  likelihoodOpts.dumpToTextStream(out);
  renderOpts.dumpToTextStream(out);
}

mrpt::maps::CMetricMap* CHilbertMap::internal_CreateFromMapDefinition(
    const mrpt::maps::TMetricMapInitializer& def) {
  const auto* d = dynamic_cast<const CHilbertMap::TMapDefinition*>(&def);
  if (d == nullptr)
    throw InvalidArgument("CHilbertMap::CreateFromMapDefinition: not a CHilbertMap definition");
  Box<2> extent;
  extent.lo = Vec<2>(d->min_x, d->min_y);
  extent.hi = Vec<2>(d->max_x, d->max_y);
  auto* map = new CHilbertMap(d->hilbertOptions, extent);
  map->insertionOptions = d->insertionOpts;
  map->likelihoodOptions = d->likelihoodOpts;
  map->renderOptions = d->renderOpts;
  return map;
}

}  // namespace sfgmp::mrpt
