/// \file test_option_table.cpp
/// \brief The option tables: text forms round-trip exactly, ranges are enforced with one
/// message format, every table is complete and names map to the faces' conventions.

#include "sfgmp/hilbert_map.hpp"
#include "sfgmp/option_table.hpp"
#include "sfgmp/rkhs_planner.hpp"
#include "sfgmp/sfgmp_planner.hpp"
#include "sfgmp/world.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <optional>
#include <set>

namespace sfgmp {
namespace {

// The message of the InvalidArgument `call` throws ("no error" when it throws none).
template <class F>
std::string message(F&& call) {
  try {
    call();
  } catch (const InvalidArgument& e) {
    return std::string(e.what());
  }
  return std::string("no error");
}

template <class M>
M roundTrip(const M& value) {
  M out{};
  fromText(toText(value), out, "test");
  return out;
}

TEST(OptionTable, LeafTextRoundTripsExactly) {
  EXPECT_EQ(roundTrip(true), true);
  EXPECT_EQ(roundTrip(false), false);
  EXPECT_EQ(roundTrip(-17), -17);
  EXPECT_EQ(roundTrip(std::uint64_t{18446744073709551615ull}), 18446744073709551615ull);
  for (double v : {0.1, 1.0 / 3.0, 1e-300, -2.5e17, 6.02214076e23})
    EXPECT_EQ(roundTrip(v), v) << toText(v);
  EXPECT_EQ(toText(0.1), "0.1");  // the shortest exact form, not 0.10000000000000001
  EXPECT_EQ(roundTrip(std::numeric_limits<double>::infinity()),
            std::numeric_limits<double>::infinity());
  EXPECT_EQ(roundTrip(FeatureKind::Nystrom), FeatureKind::Nystrom);
  EXPECT_EQ(roundTrip(KernelType::Matern52), KernelType::Matern52);
  const Vec<3> p(1.5, -2.0, 1.0 / 7.0);
  EXPECT_EQ(roundTrip(p), p);
  Eigen::Matrix2d m;
  m << 2, 0.5, 0.5, 1;
  EXPECT_EQ(roundTrip(m), m);
  EXPECT_EQ(toText(m), "2,0.5;0.5,1");
  const std::vector<Vec<2>> list = {Vec<2>(0, 0), Vec<2>(0.35, -0.1)};
  EXPECT_EQ(roundTrip(list), list);
  std::optional<Vec<2>> none, some = Vec<2>(1, 2);
  EXPECT_FALSE(roundTrip(none).has_value());
  EXPECT_EQ(*roundTrip(some), *some);
  Box<2> box{Vec<2>(-1, -2), Vec<2>(3, 4)};
  const Box<2> back = roundTrip(box);
  EXPECT_EQ(back.lo, box.lo);
  EXPECT_EQ(back.hi, box.hi);
  EXPECT_EQ(roundTrip(std::vector<int>{5, 50, 100}), (std::vector<int>{5, 50, 100}));
}

TEST(OptionTable, FromTextAcceptsSpacesAndAliases) {
  Vec<2> p;
  fromText("1 2", p, "p");
  EXPECT_EQ(p, Vec<2>(1, 2));
  fromText(" 3, 4 ", p, "p");
  EXPECT_EQ(p, Vec<2>(3, 4));
  KernelType k{};
  fromText("rbf", k, "kernel");
  EXPECT_EQ(k, KernelType::SquaredExponential);
  bool b = false;
  fromText("yes", b, "b");
  EXPECT_TRUE(b);
}

TEST(OptionTable, MalformedTextNamesInputAndExpectation) {
  double d = 0;
  int i = 0;
  Vec<2> p;
  FeatureKind f{};
  EXPECT_EQ(message([&] { fromText("abc", d, "--gamma"); }), "--gamma = 'abc': expected a number");
  EXPECT_EQ(message([&] { fromText("nan", d, "--gamma"); }), "--gamma = 'nan': expected a number");
  EXPECT_EQ(message([&] { fromText("2.5", i, "--epochs"); }),
            "--epochs = '2.5': expected an integer");
  EXPECT_EQ(message([&] { fromText("99999999999", i, "--epochs"); }),
            "--epochs = '99999999999': expected an integer");
  EXPECT_EQ(message([&] { fromText("1,2,3", p, "--start-heading"); }),
            "--start-heading = '1,2,3': expected 2 numbers per point, got 3");
  EXPECT_EQ(message([&] { fromText("1,,2", p, "p"); }), "p = '1,,2': empty item in the list");
  EXPECT_EQ(message([&] { fromText("cubic", f, "--features"); }),
            "--features = 'cubic': expected sparse, fourier or nystrom");
  std::uint64_t u = 0;
  EXPECT_EQ(message([&] { fromText("-1", u, "--seed"); }),
            "--seed = '-1': expected a non-negative integer");
}

TEST(OptionTable, ValidateUsesTheTableRangesWithHumanNumbers) {
  SfgmpOptions<2> o;
  EXPECT_NO_THROW(o.validate());
  o.batchSize = 0;
  try {
    o.validate();
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_STREQ(e.what(), "SfgmpOptions::batchSize must be >= 1, got 0");
  }
  o = {};
  o.metrics.successThreshold = 1.5;
  EXPECT_THROW(o.validate(), InvalidArgument);
  o = {};
  o.path.kernel.lengthScale = -1e300;
  try {
    o.validate();
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_STREQ(e.what(), "SfgmpOptions::path.kernel.lengthScale must be > 0, got -1e+300");
  }
  o = {};
  o.outputSamples = 1;  // 0 (automatic) or >= 2
  EXPECT_THROW(o.validate(), InvalidArgument);
  o.outputSamples = 0;
  EXPECT_NO_THROW(o.validate());
  o.startHeading = Vec<2>(std::nan(""), 0);
  EXPECT_THROW(o.validate(), InvalidArgument);
  o = {};
  o.stepSize = std::numeric_limits<double>::infinity();
  EXPECT_THROW(o.validate(), InvalidArgument);  // not orInfinite()

  HilbertMapOptions h;
  h.features = static_cast<FeatureKind>(7);
  EXPECT_THROW(h.validate(), InvalidArgument);
}

TEST(OptionTable, FieldsTextRoundTripsAWholeStruct) {
  SfgmpOptions<3> o;
  o.batchSize = 7;
  o.lambda = 0.125;
  o.seed = 99;
  o.bodyPoints = discFootprint<3>(0.3, 6, true);
  o.goalHeading = Vec<3>(1, 0, 0);
  o.path.kernel.type = KernelType::Matern52;
  o.path.coregionalisation = Eigen::Vector3d(1, 2, 3).asDiagonal();
  o.metrics.successThreshold = 0.4;
  const std::string text = fieldsToText(o);
  EXPECT_NE(text.find("path.kernel.type = matern52\n"), std::string::npos) << text;
  SfgmpOptions<3> back;
  fieldsFromText(text, back, "header");
  EXPECT_EQ(fieldsToText(back), text);
  EXPECT_EQ(back.bodyPoints.size(), o.bodyPoints.size());
  EXPECT_EQ(back.path.coregionalisation, o.path.coregionalisation);

  EXPECT_THROW(fieldsFromText("noSuchField = 1\n", back, "header"), InvalidArgument);
  EXPECT_THROW(fieldsFromText("batchSize 3\n", back, "header"), InvalidArgument);
  EXPECT_FALSE(setFieldText(back, "nope", "1", "x"));
  EXPECT_TRUE(setFieldText(back, "metrics.spacing", "0.01", "x"));
  EXPECT_EQ(back.metrics.spacing, 0.01);
}

template <class T>
void expectWellFormed() {
  std::set<std::string> names;
  OptionTable<T>::visit([&](const auto& f) {
    EXPECT_TRUE(names.insert(f.info.name).second) << OptionTable<T>::name << "." << f.info.name;
    EXPECT_GT(std::string(f.info.doc).size(), 5u) << f.info.name;
  });
  // The defaults themselves are valid.
  const T defaults{};
  EXPECT_NO_THROW(validateFields(defaults)) << OptionTable<T>::name;
}

TEST(OptionTable, EveryTableHasUniqueDocumentedFieldsAndValidDefaults) {
  expectWellFormed<HilbertMapOptions>();
  expectWellFormed<PathKernel>();
  expectWellFormed<GPPathOptions<2>>();
  expectWellFormed<PathMetricsOptions>();
  expectWellFormed<SfgmpOptions<2>>();
  expectWellFormed<SfgmpOptions<3>>();
  expectWellFormed<RkhsOptions<2>>();
  expectWellFormed<ScanSamplingOptions>();
  expectWellFormed<WorldOptions<2>>();
  expectWellFormed<WorldSamplingOptions>();
}

TEST(OptionTable, NamesForTheFaces) {
  EXPECT_EQ(snakeCase("learningRate"), "learning_rate");
  EXPECT_EQ(snakeCase("lambda"), "lambda_");
  EXPECT_EQ(snakeCase("l2"), "l2");
  EXPECT_EQ(kebabCase("timeBudget"), "time-budget");
  EXPECT_EQ(kebabCase("path.kernel.lengthScale"), "path.kernel.length-scale");
  FieldInfo info;
  info.lo = 0;
  info.loOpen = true;
  EXPECT_EQ(info.rangeText(), "> 0");
  info.hi = 1;
  EXPECT_EQ(info.rangeText(), "in (0, 1]");
  info = {};
  info.lo = 2;
  info.zeroMeansAuto = true;
  EXPECT_EQ(info.rangeText(), ">= 2 or 0 (automatic)");
  EXPECT_TRUE(info.accepts(0));
  EXPECT_FALSE(info.accepts(1));
}

// A struct with the leaf types the plugins' tables use: an optional box, a list of names.
struct CropOptions {
  std::optional<Box<3>> crop;
  std::vector<std::string> names = {"a", "b"};
};

}  // namespace

template <>
struct OptionTable<CropOptions> {
  static constexpr const char* name = "CropOptions";
  template <class V>
  static void visit(V&& v) {
    v(field("crop", &CropOptions::crop, "m", "keep only points inside this box; none: all"));
    v(field("names", &CropOptions::names, "", "names, in order"));
  }
};

namespace {

TEST(OptionTable, OptionalBoxesAndNameListsRoundTripAndValidate) {
  std::optional<Box<3>> none, some = Box<3>{Vec<3>(-1, -2, 0.1), Vec<3>(3, 4, 1.0 / 3.0)};
  EXPECT_EQ(toText(none), "none");
  EXPECT_FALSE(roundTrip(none).has_value());
  const auto back = roundTrip(some);
  ASSERT_TRUE(back.has_value());
  EXPECT_EQ(back->lo, some->lo);
  EXPECT_EQ(back->hi, some->hi);
  std::optional<Box<3>> parsed = some;
  fromText("None", parsed, "crop");
  EXPECT_FALSE(parsed.has_value());
  fromText("0 0 0; 1 1 1", parsed, "crop");
  ASSERT_TRUE(parsed.has_value());
  EXPECT_EQ(parsed->hi, Vec<3>(1, 1, 1));
  EXPECT_EQ(message([&] { fromText("0,0,0", parsed, "--crop"); }),
            "--crop = '0,0,0': expected lo;hi corners");

  const std::vector<std::string> names = {"sfgmp", "rrtstar", "prmstar"};
  EXPECT_EQ(toText(names), "sfgmp,rrtstar,prmstar");
  EXPECT_EQ(roundTrip(names), names);
  std::vector<std::string> words;
  fromText(" a , b ", words, "w");
  EXPECT_EQ(words, (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(message([&] { fromText("a,,b", words, "--planners"); }),
            "--planners = 'a,,b': empty item in the list");

  CropOptions o;
  EXPECT_NO_THROW(validateFields(o));  // unset: nothing to check
  o.crop = Box<3>{Vec<3>(0, 0, 0), Vec<3>(1, -1, 1)};
  EXPECT_EQ(message([&] { validateFields(o); }),
            "CropOptions::crop must be a box with lo <= hi, got 0,0,0;1,-1,1");
  o.crop = Box<3>{Vec<3>(0, 0, 0), Vec<3>(1, std::nan(""), 1)};
  EXPECT_EQ(message([&] { validateFields(o); }), "CropOptions::crop is not finite");
  o.crop = Box<3>{Vec<3>(0, 0, 0), Vec<3>(0, 2, 2)};  // flat boxes are boxes
  EXPECT_NO_THROW(validateFields(o));
  const std::string text = fieldsToText(o);
  EXPECT_EQ(text, "crop = 0,0,0;0,2,2\nnames = a,b\n");
  CropOptions again;
  fieldsFromText(text, again, "header");
  EXPECT_EQ(fieldsToText(again), text);
}

}  // namespace
}  // namespace sfgmp
