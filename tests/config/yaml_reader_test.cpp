// The one YAML reader (uwb/config/yaml_reader.hpp): typed getters, bounds printed as plain numbers,
// one error line "<file>: <key>: <problem>".
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "uwb/config/deployment.hpp"
#include "uwb/config/yaml_reader.hpp"

namespace {
using uwb::config::Bounds;
using uwb::config::ConfigError;
using uwb::config::plain_number;
using uwb::config::YamlReader;

// What `read` throws, or "(read)" when it does not.
template <typename F>
std::string error_of(F read) {
  try {
    read();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(read)";
}

TEST(YamlReader, PlainNumbers) {
  EXPECT_EQ(plain_number(0.001), "0.001");
  EXPECT_EQ(plain_number(3600.0), "3600");
  EXPECT_EQ(plain_number(-0.5), "-0.5");
  EXPECT_EQ(plain_number(1e-6), "0.000001");
  EXPECT_EQ(plain_number(1e9), "1000000000");
}

TEST(YamlReader, BoundsInPlainWords) {
  EXPECT_EQ(Bounds::in(0.001, 3600.0, "seconds").describe(), "in 0.001..3600 seconds");
  EXPECT_EQ(Bounds::at_least(0.0).describe(), ">= 0");
  EXPECT_EQ(Bounds::positive("metres").describe(), "> 0 metres");
  EXPECT_EQ(Bounds::above_up_to(0.0, 1000.0, "Hz").describe(), "> 0 and <= 1000 Hz");
  EXPECT_FALSE(Bounds::positive().contains(0.0));
  EXPECT_TRUE(Bounds::above_up_to(0.0, 1000.0).contains(1000.0));
  EXPECT_EQ(Bounds::at_least(0.0, "seconds").with_note("0 = never").problem("-1"),
            "must be >= 0 seconds, got -1 (0 = never)");
}

TEST(YamlReader, OneLineNamingFileKeyAndBound) {
  const YamlReader r("f.yaml", "/base");
  const YAML::Node n = YAML::Load("{a: 0.0005, b: x, c: [1, 2], d: 7, e: rel/p, f: maybe, g: 1.5}");
  EXPECT_EQ(error_of([&] { r.number(n["a"], "s.a", Bounds::in(0.001, 3600.0, "seconds")); }),
            "f.yaml: s.a: must be in 0.001..3600 seconds, got 0.0005");
  EXPECT_EQ(error_of([&] { r.number(n["b"], "s.b"); }), "f.yaml: s.b: expected a number, got 'x'");
  EXPECT_EQ(error_of([&] { r.vec3(n["c"], "s.c"); }), "f.yaml: s.c: expected a list [x, y, z] in metres");
  EXPECT_EQ(error_of([&] { r.numbers(n["c"], "s.c", 3); }), "f.yaml: s.c: expected a list of 3 numbers");
  EXPECT_EQ(error_of([&] { r.integer(n["d"], "s.d", 0, 5); }), "f.yaml: s.d: must be in 0..5, got 7");
  EXPECT_EQ(error_of([&] { r.boolean(n["f"], "s.f"); }), "f.yaml: s.f: expected true or false, got 'maybe'");
  EXPECT_EQ(error_of([&] { r.require_map(n, "s", {"a", "b"}); }), "f.yaml: s.c: unknown key (did you mean a?)");
  EXPECT_EQ(error_of([&] { r.parse("[1, 2"); }).rfind("f.yaml: line 1: not valid YAML: ", 0), 0u);
  EXPECT_EQ(r.path(n["e"], "s.e"), "/base/rel/p");
  EXPECT_EQ(r.seconds(n["g"], "s.g", Bounds::in(0.0, 10.0)).count(), 1500);
  EXPECT_EQ(r.numbers(n["c"], "s.c", 2), (std::vector<double>{1.0, 2.0}));
}

TEST(YamlReader, LoadNamesTheFile) {
  EXPECT_EQ(error_of([] { YamlReader("/nonexistent/s.yaml").load(); }), "/nonexistent/s.yaml: cannot read: no such file");
}

}  // namespace
