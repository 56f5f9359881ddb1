#include "common/params.h"

#include <gtest/gtest.h>

namespace mmrl {
namespace {

struct Inner {
  int count = 3;
  std::vector<double> edges = {0.1, 0.5};
  template <class S, class V>
  static void Fields(S& s, V& v) {
    v("count", s.count, Spec("", "how many").AtLeast(1));
    v("edges", s.edges, Spec("", "edges").Above(0).Below(1).NonEmpty().Increasing());
  }
};

struct Outer {
  double speed = 0.4;
  std::string name = "run";
  Inner inner;
  template <class S, class V>
  static void Fields(S& s, V& v) {
    v("speed", s.speed, Spec("m/s", "speed").Above(0));
    v("name", s.name, Spec("", "name").FileName());
    v.Section("inner", s.inner);
  }
};

std::string ErrorOf(const Outer& o) {
  try {
    CheckFields(o);
  } catch (const ParameterError& e) {
    return e.what();
  }
  return "";
}

TEST(Params, ChecksEveryFieldByItsSpecWithDottedNames) {
  Outer o;
  EXPECT_EQ(ErrorOf(o), "");
  o.speed = -1;
  EXPECT_EQ(ErrorOf(o), "speed: expected a number > 0, got -1");
  o = Outer{};
  o.inner.count = 0;
  EXPECT_EQ(ErrorOf(o), "inner.count: expected an integer >= 1, got 0");
  o = Outer{};
  o.inner.edges = {0.5, 0.2};
  EXPECT_NE(ErrorOf(o).find("inner.edges: expected a list of numbers (at least 1), increasing, each in (0, 1)"),
            std::string::npos)
      << ErrorOf(o);
  o = Outer{};
  o.name = "a b";
  EXPECT_NE(ErrorOf(o).find("name: expected a name of letters"), std::string::npos);
  o = Outer{};
  o.speed = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(ErrorOf(o).find("speed: expected a number > 0, got nan"), std::string::npos) << ErrorOf(o);
}

TEST(Params, ErrorsCarryTheirParametersAndNest) {
  const ParameterError e(std::vector<std::string>{"a", "b"}, "too close");
  EXPECT_STREQ(e.what(), "a, b: too close");
  const ParameterError inner = e.Within("spawn");
  EXPECT_EQ(inner.Parameters(), (std::vector<std::string>{"spawn.a", "spawn.b"}));
  EXPECT_EQ(inner.Problem(), "too close");
  try {
    ValidateWithin("planner", [] { throw ParameterError("discount", "bad"); });
    FAIL();
  } catch (const ParameterError& p) {
    EXPECT_STREQ(p.what(), "planner.discount: bad");
  }
}

}  // namespace
}  // namespace mmrl
