/// \file fuzz_dataset_native.cpp
/// \brief Native datasets (.hds, io::loadDataset) in 2D and 3D; a file that loads is canonical:
/// saved again, it is the same bytes.

#include "fuzz_support.hpp"

#include "sfgmp/io/atomic_file.hpp"
#include "sfgmp/io/dataset_file.hpp"

using namespace sfgmp;

template <int D>
void readBack(const std::string& path, const std::string& input) {
  fuzz::expectNoCrash([&] {
    const LabelledPoints<D> data = io::loadDataset<D>(path);
    const std::string again = path + ".again.hds";
    io::saveDataset(data, again);
    fuzz::require(io::readFile(again) == input, "a loaded .hds saves to the same bytes");
  });
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::init();
  const std::string path = fuzz::writeInput(data, size, ".hds");
  const std::string input(reinterpret_cast<const char*>(data), size);
  readBack<2>(path, input);
  readBack<3>(path, input);
  return 0;
}
