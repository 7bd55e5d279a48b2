/// \file test_memory_budget.cpp
/// \brief The process-wide memory budget: parsing, formatting, the check and its message.

#include "sfgmp/memory_budget.hpp"

#include <gtest/gtest.h>

namespace sfgmp {
namespace {

TEST(MemoryBudget, ParsesUnitsAndPercentages) {
  EXPECT_EQ(parseByteSize("4000"), 4000u);
  EXPECT_EQ(parseByteSize("2K"), 2048u);
  EXPECT_EQ(parseByteSize("512M"), 512ull << 20);
  EXPECT_EQ(parseByteSize("6G"), 6ull << 30);
  EXPECT_EQ(parseByteSize("6GiB"), 6ull << 30);
  EXPECT_EQ(parseByteSize("1.5gb"), 3ull << 29);
  EXPECT_EQ(parseByteSize(" 1T "), 1ull << 40);
  if (physicalMemory() > 0) {
    EXPECT_EQ(parseByteSize("100%"), physicalMemory());
  }
  for (const char* bad : {"", "x", "-1G", "5Q", "nan", "1e30", "200%"})
    EXPECT_THROW(parseByteSize(bad, "--max-memory"), InvalidArgument) << bad;
  try {
    parseByteSize("lots", "--max-memory");
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("--max-memory: 'lots'"), std::string::npos);
  }
}

TEST(MemoryBudget, FormatsHumanSizes) {
  EXPECT_EQ(formatBytes(512), "512 B");
  EXPECT_EQ(formatBytes(3.0 * (1 << 20)), "3 MiB");
  EXPECT_EQ(formatBytes(1.5 * (1 << 30)), "1.5 GiB");
  EXPECT_EQ(formatCount(950), "950");
  EXPECT_EQ(formatCount(1.436829450e9), "1.44e+09");
}

TEST(MemoryBudget, CheckThrowsNamingInputSizeAndBudget) {
  ScopedMemoryBudget scoped(1ull << 30);
  EXPECT_EQ(memoryBudget(), 1ull << 30);
  EXPECT_NO_THROW(checkMemory(1e6, 8, "small"));
  try {
    checkMemory(2e9, 8, "map.hmap: weights");
    FAIL();
  } catch (const ResourceLimit& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("map.hmap: weights"), std::string::npos) << m;
    EXPECT_NE(m.find("2e+09"), std::string::npos) << m;
    EXPECT_NE(m.find("14.9 GiB"), std::string::npos) << m;
    EXPECT_NE(m.find("1 GiB"), std::string::npos) << m;
  }
  // Absurd counts and NaN cannot overflow or slip through.
  EXPECT_THROW(checkMemory(1e300, 1e300, "huge"), ResourceLimit);
  EXPECT_THROW(checkMemory(std::nan(""), 8, "nan"), ResourceLimit);
  EXPECT_THROW(checkMemory(-1, 8, "negative"), ResourceLimit);
}

TEST(MemoryBudget, ScopedBudgetRestores) {
  const auto before = memoryBudget();
  {
    ScopedMemoryBudget scoped(12345);
    EXPECT_EQ(memoryBudget(), 12345u);
  }
  EXPECT_EQ(memoryBudget(), before);
  setMemoryBudget(0);
  EXPECT_EQ(memoryBudget(), defaultMemoryBudget());
}

}  // namespace
}  // namespace sfgmp
