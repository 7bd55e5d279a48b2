/// \file fuzz_dataset_csv.cpp
/// \brief CSV datasets (io::readDatasetCsv) in 2D and 3D; what loads writes back as CSV that
/// reads to the same points, labels and scan ids.

#include "fuzz_support.hpp"

#include "sfgmp/io/dataset_file.hpp"

#include <sstream>

using namespace sfgmp;

template <int D>
void readBack(const std::string& text) {
  fuzz::expectNoCrash([&] {
    std::istringstream in(text);
    const LabelledPoints<D> data = io::readDatasetCsv<D>(in, "fuzz.csv");
    std::ostringstream out;
    io::writeDatasetCsv(data, out);
    std::istringstream back(out.str());
    const LabelledPoints<D> again = io::readDatasetCsv<D>(back, "again.csv");
    fuzz::require(again.points == data.points && again.labels == data.labels &&
                      again.scan == data.scan,
                  "CSV round trip is exact");
  });
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::init();
  const std::string text(reinterpret_cast<const char*>(data), size);
  readBack<2>(text);
  readBack<3>(text);
  return 0;
}
