// The registries of contact laws and swelling drivers: every registered name is reachable from a
// scene file, constructs what it names, and is listed in `swelldem simulate --help`; an unknown
// name is refused with its place and the known names.
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "swelldem/dem/contact_laws.hpp"
#include "swelldem/dem/drivers.hpp"
#include "swelldem/dem/scene.hpp"
#include "swelldem/error.hpp"
#include "support/cli.hpp"

namespace {
using namespace swelldem;
using namespace swelldem::dem;

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

TEST(DemRegistry, EveryContactLawIsReachableByName) {
  ASSERT_EQ(contact_laws().size(), std::tuple_size_v<ContactLawTypes>);
  for (const auto& l : contact_laws()) {
    const Scene s = parse_scene(fmt::format("contact_law = \"{}\"\n", l.name), "scene.toml");
    EXPECT_EQ(s.contact_law, l.law);
    EXPECT_EQ(to_string(l.law), l.name);
    // The enum value dispatches to the law's own type.
    EXPECT_EQ(with_contact_law(l.law, [](auto law) { return decltype(law)::name; }), l.name);
    EXPECT_FALSE(l.summary.empty());
  }
}

TEST(DemRegistry, EveryDriverIsReachableByName) {
  for (const auto& d : drivers()) {
    const Scene s = parse_scene(fmt::format("driver = \"{}\"\n", d.name), "scene.toml");
    EXPECT_EQ(s.driver, d.driver);
    EXPECT_EQ(to_string(d.driver), d.name);
    EXPECT_NE(make_driver(d.driver), nullptr);
    EXPECT_FALSE(d.summary.empty());
  }
}

TEST(DemRegistry, UnknownNamesListTheKnownOnes) {
  try {
    parse_scene("force = 1.0\ncontact_law = \"hooke\"\n", "scene.toml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().line, 2);
    EXPECT_TRUE(contains(e.what(), "hertz_mindlin, linear")) << e.what();
  }
  try {
    Scene s;
    set_override(s, "driver=fast");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_TRUE(contains(e.what(), "rate, quasi_static")) << e.what();
  }
}

TEST(DemRegistry, HelpListsEveryName) {
  const auto help = test::run_cli("simulate --help");
  EXPECT_EQ(help.status, 0);
  for (const auto& l : contact_laws()) {
    EXPECT_TRUE(contains(help.out, std::string(l.name))) << l.name;
    EXPECT_TRUE(contains(help.out, std::string(l.summary))) << l.summary;
  }
  for (const auto& d : drivers()) {
    EXPECT_TRUE(contains(help.out, std::string(d.name))) << d.name;
    EXPECT_TRUE(contains(help.out, std::string(d.summary))) << d.summary;
  }
}

}  // namespace
