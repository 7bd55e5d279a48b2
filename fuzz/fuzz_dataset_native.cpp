/// \file fuzz_dataset_native.cpp
/// \brief Native datasets (.hds, io::loadDataset) in 2D and 3D; a file that loads is canonical:
/// saved again, it is the same bytes (an older format version: a fixed point of the current one).

#include "fuzz_support.hpp"

#include "sfgmp/io/atomic_file.hpp"
#include "sfgmp/io/dataset_file.hpp"

using namespace sfgmp;

template <int D>
void readBack(const std::string& path, const std::string& input) {
  fuzz::expectNoCrash([&] {
    const LabelledPoints<D> data = io::loadDataset<D>(path);
    const std::string again = fuzz::scratchPath(".again.hds");
    io::saveDataset(data, again);
    const std::string saved = io::readFile(again);
    if (fuzz::sameFormatVersion(saved, input)) {
      fuzz::require(saved == input, "a loaded .hds saves to the same bytes");
    } else {  // an older version: loaded and saved again, the current version is a fixed point
      const std::string twice = fuzz::scratchPath(".twice.hds");
      io::saveDataset(io::loadDataset<D>(again), twice);
      fuzz::require(io::readFile(twice) == saved, "an older .hds re-saves to a fixed point");
    }
  });
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::init();
  const std::string raw(reinterpret_cast<const char*>(data), size);
  // As mutated (the checksum rejects almost all), then re-signed (the body parser sees them).
  for (const std::string& input : {raw, fuzz::withValidChecksum(raw)}) {
    const std::string path = fuzz::writeInput(
        reinterpret_cast<const std::uint8_t*>(input.data()), input.size(), ".hds");
    readBack<2>(path, input);
    readBack<3>(path, input);
  }
  return 0;
}
