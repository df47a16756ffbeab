// Parameter declarations (core/include/areabench/params.hpp): one declaration gives the default,
// the type, the range, the parser and the messages; strict integers and numbers.
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include "areabench/params.hpp"
#include "areabench/registry.hpp"

namespace {

using namespace areabench;

struct Opts {
  int n = 3;
  double step = 0.5;
  bool fast = true;
  std::string mode = "a";
  long long big = 7;
  unsigned seed = 1;
};

const ParamSet<Opts>& opts_params() {
  static const ParamSet<Opts> ps = [] {
    ParamSet<Opts> s("demo");
    s.add("n", &Opts::n, "a count").range(0, 10);
    s.add("step", &Opts::step, "a step").above(0);
    s.add("fast", &Opts::fast, "a switch");
    s.add("mode", &Opts::mode, "a mode").choices({"a", "b"});
    s.add("big", &Opts::big, "a resource").range(1, 100).limit_env("AREABENCH_TEST_DEMO_BIG");
    s.add("seed", &Opts::seed, "unsigned: its own range");
    s.check([](const Opts& o) { return o.n > o.big ? "n = " + std::to_string(o.n) + " exceeds big = " + std::to_string(o.big) : ""; });
    return s;
  }();
  return ps;
}

// The message of the std::invalid_argument f throws ("" if none).
template <class F>
std::string error_of(F f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(Params, DeclarationGivesTypeDefaultAndRange) {
  const auto& specs = opts_params().specs();
  ASSERT_EQ(specs.size(), 6u);
  EXPECT_EQ(specs[0].name, "n");
  EXPECT_EQ(specs[0].type, ParamType::Int);
  EXPECT_EQ(specs[0].default_value, "3");
  EXPECT_EQ(specs[0].range_text(), "[0, 10]");
  EXPECT_EQ(specs[1].type, ParamType::Real);
  EXPECT_EQ(specs[1].default_value, "0.5");
  EXPECT_EQ(specs[1].range_text(), "(0, inf)");
  EXPECT_EQ(specs[2].type, ParamType::Bool);
  EXPECT_EQ(specs[2].default_value, "true");
  EXPECT_EQ(specs[3].type, ParamType::String);
  EXPECT_EQ(specs[3].range_text(), "a | b");
  EXPECT_EQ(specs[5].range_text(), "[0, 4294967295]");  // unsigned int: the member's own range

  const Opts d = opts_params().defaults();
  EXPECT_EQ(d.n, 3);
  EXPECT_EQ(d.step, 0.5);
  EXPECT_TRUE(d.fast);
  EXPECT_EQ(d.mode, "a");

  const Opts o = opts_params().parse({{"n", "10"}, {"big", "10"}, {"step", "2.5e-3"}, {"fast", "0"}, {"mode", "b"}, {"seed", "4294967295"}});
  EXPECT_EQ(o.n, 10);
  EXPECT_EQ(o.step, 2.5e-3);
  EXPECT_FALSE(o.fast);
  EXPECT_EQ(o.mode, "b");
  EXPECT_EQ(o.seed, 4294967295u);
}

TEST(Params, RangeTypeAndChoiceMessagesNameOwnerKeyAndExpectation) {
  const auto& ps = opts_params();
  EXPECT_EQ(error_of([&] { ps.parse({{"n", "11"}}); }), "demo:n = 11 is out of range: expected an integer in [0, 10]");
  EXPECT_EQ(error_of([&] { ps.parse({{"n", "-1"}}); }), "demo:n = -1 is out of range: expected an integer in [0, 10]");
  EXPECT_EQ(error_of([&] { ps.parse({{"step", "0"}}); }), "demo:step = 0 is out of range: expected a number in (0, inf)");
  EXPECT_EQ(error_of([&] { ps.parse({{"fast", "yes"}}); }), "demo:fast = 'yes': expected true, false, 1 or 0");
  EXPECT_EQ(error_of([&] { ps.parse({{"mode", "c"}}); }), "demo:mode = 'c': expected one of a | b");
  // 2^32 + 1 is not truncated to 1, and 2^64 - 1 wrapped from -1 does not pass for unsigned.
  EXPECT_NE(error_of([&] { ps.parse({{"seed", "4294967297"}}); }).find("expected an integer in [0, 4294967295]"), std::string::npos);
  EXPECT_NE(error_of([&] { ps.parse({{"seed", "-1"}}); }).find("out of range"), std::string::npos);
  EXPECT_NE(error_of([&] { ps.parse({{"n", "99999999999999999999"}}); }).find("expected an integer"), std::string::npos);
  // Cross-parameter rule.
  EXPECT_EQ(error_of([&] { ps.parse({{"n", "9"}, {"big", "8"}}); }), "demo: n = 9 exceeds big = 8");
}

TEST(Params, StrictIntegersAndNumbers) {
  for (const char* bad : {"", "+1", " 1", "1 ", "0x10", "1e3", "1.0", "1,", "--1", "1-"})
    EXPECT_FALSE(parse_integer(bad).has_value()) << "'" << bad << "'";
  EXPECT_EQ(parse_integer("-12").value(), -12);
  EXPECT_EQ(parse_integer("007").value(), 7);
  for (const char* bad : {"", "nan", "inf", "-inf", "1e400", "0x1p3", " 1", "1 ", "1,5", "+1", "e5"})
    EXPECT_FALSE(parse_number(bad).has_value()) << "'" << bad << "'";
  EXPECT_EQ(parse_number("-2.5e-3").value(), -2.5e-3);
  EXPECT_EQ(parse_number("1e8").value(), 1e8);
  EXPECT_EQ(format_number(0.9), "0.9");
  EXPECT_EQ(parse_number(format_number(0.1 + 0.2)).value(), 0.1 + 0.2);
}

TEST(Params, UnknownKeyListsTheKnownOnesWithRanges) {
  const std::string e = error_of([&] { opts_params().parse({{"m", "1"}}); });
  EXPECT_NE(e.find("unknown parameter 'm' for 'demo'"), std::string::npos) << e;
  EXPECT_NE(e.find("n (int [0, 10], default 3)"), std::string::npos) << e;
  EXPECT_NE(e.find("mode (string a | b, default a)"), std::string::npos) << e;
}

TEST(Params, DuplicateKeysAndDeclarations) {
  EXPECT_EQ(error_of([] { parse_spec("lookback:n=1,n=2"); }), "parameter 'n' given twice in spec 'lookback:n=1,n=2'");
  EXPECT_NE(error_of([] { parse_spec("lookback:n=1,"); }).find("expected key=value"), std::string::npos);
  EXPECT_NE(error_of([] { parse_spec("lookback:=1"); }).find("expected key=value"), std::string::npos);
  ParamSet<Opts> s("twice");
  s.add("n", &Opts::n, "first");
  EXPECT_THROW(s.add("n", &Opts::big, "second"), std::logic_error);
}

TEST(Params, ResourceLimitNamesTheVariableThatRaisesIt) {
  const auto& ps = opts_params();
  unsetenv("AREABENCH_TEST_DEMO_BIG");
  const std::string e = error_of([&] { ps.parse({{"big", "1000"}}); });
  EXPECT_EQ(e, "demo:big = 1000 is above the resource limit 100 (expected [1, 100]; set the environment variable "
               "AREABENCH_TEST_DEMO_BIG to raise the limit)");
  setenv("AREABENCH_TEST_DEMO_BIG", "5000", 1);
  EXPECT_EQ(ps.parse({{"big", "1000"}}).big, 1000);
  // Strict: a positive decimal integer for an integer parameter (no hex, sign, fraction, blank).
  for (const char* bad : {"lots", "0x10", "-1", "0", "+5", " 5", "5.5", "1e3", "99999999999"}) {
    setenv("AREABENCH_TEST_DEMO_BIG", bad, 1);
    EXPECT_NE(error_of([&] { ps.parse({{"big", "1000"}}); })
                  .find("AREABENCH_TEST_DEMO_BIG = '" + std::string(bad) + "': expected a positive integer"),
              std::string::npos)
        << bad;
  }
  unsetenv("AREABENCH_TEST_DEMO_BIG");
}

TEST(Params, ValidateChecksOptionsBuiltInCode) {
  Opts o;
  EXPECT_NO_THROW(opts_params().validate(o));
  o.n = 11;
  EXPECT_EQ(error_of([&] { opts_params().validate(o); }), "demo:n = 11 is out of range: expected an integer in [0, 10]");
  o.n = 1;
  o.mode = "z";
  EXPECT_EQ(error_of([&] { opts_params().validate(o); }), "demo:mode = 'z': expected one of a | b");
}

struct Outer {
  Opts inner;
  bool extra = false;
};

TEST(Params, IncludeWithPrefixBindsANestedSet) {
  ParamSet<Outer> s("outer");
  s.add("extra", &Outer::extra, "own parameter");
  s.include(opts_params(), [](Outer& o) -> Opts& { return o.inner; }, "d_");
  ASSERT_EQ(s.specs().size(), 7u);
  EXPECT_EQ(s.specs()[1].name, "d_n");
  const Outer o = s.parse({{"extra", "true"}, {"d_n", "4"}});
  EXPECT_TRUE(o.extra);
  EXPECT_EQ(o.inner.n, 4);
  EXPECT_EQ(o.inner.mode, "a");
  EXPECT_NE(error_of([&] { s.parse({{"d_n", "40"}}); }).find("outer:d_n = 40 is out of range"), std::string::npos);
}

// Every registered parameter has a type, help, a default inside its own range, and integers and
// reals a declared range.
TEST(Params, EveryRegisteredDefaultIsValid) {
  auto check = [](const std::string& owner, const std::vector<ParamSpec>& specs) {
    for (const auto& p : specs) {
      EXPECT_FALSE(p.help.empty()) << owner << ":" << p.name;
      EXPECT_NO_THROW(check_param_value(owner, p, p.default_value)) << owner << ":" << p.name;
      if (p.type == ParamType::Int || p.type == ParamType::Real) {
        EXPECT_TRUE(p.min.has_value() || p.max.has_value()) << owner << ":" << p.name << " has no declared range";
      }
    }
  };
  for (const auto& s : solver_registry().all()) check(s.name, s.params);
  for (const auto& p : problem_registry().all()) check(p.name, p.params);
  for (const auto& o : objective_registry().all()) check(o.name, o.params);
}

}  // namespace
