// The configurator's cfg merge (--set overrides, the entries that reach each functionality
// slot) and its reload diff, on a component that is never configured: no thread runs and no
// plugin is loaded.
#include <cstdio>
#include <fstream>

#include "TestSupport.hpp"
#include "config/Configurator.hpp"
#include "plugins/Greeter.hpp"

namespace {

using star::ComponentConfig;
using star::detail::mergedProperties;
using star::detail::planReload;
using star::detail::recordReload;
using star::detail::ReloadPlan;
using star::detail::slotConfig;
using star::detail::withOverrides;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

class Work final : public star::PeriodicActivity {
 public:
  Work(star::StarComponent& c, std::string name) : PeriodicActivity(c, std::move(name), 0.01) {
    registerFunctionality(greeter);
    registerPublisher(out);
  }
  star::VFunctionality<startest::Greeter> greeter{"Greeter", "startest_greeter_plugin"};
  star::VPublisher<double> out{"out"};

 protected:
  star::Status updateHook(const star::Cycle& /*cycle*/) override { return star::Status::Ok(); }
};

class TwoWorks final : public star::StarComponent {
 public:
  TwoWorks() { setName("C"); }
  Work a{*this, "A"};
  Work b{*this, "B"};
};

ComponentConfig cfg(const std::string& body) {
  return startest::cfgFromText("<component name=\"C\">" + body + "</component>", "C.xml");
}

std::string greeting(const std::string& activity, const std::string& value,
                     const std::string& plugin = "") {
  return "<activity name=\"" + activity + "\"><functionalities><functionality name=\"Greeter\"" +
         (plugin.empty() ? "" : " plugin=\"" + plugin + "\"") + "><property name=\"Greeting\">" +
         value + "</property></functionality></functionalities></activity>";
}

std::vector<star::Override> sets(std::initializer_list<const char*> texts) {
  std::vector<star::Override> out;
  for (const char* t : texts) {
    auto o = star::parseOverride(t);
    EXPECT_TRUE(o.ok()) << o.message();
    if (o) out.push_back(o.value());
  }
  return out;
}

ReloadPlan plan(const TwoWorks& c, const ComponentConfig& was, const ComponentConfig& next,
                bool swappable = true) {
  return planReload(was, next, c.name(), c.activities(),
                    [swappable](const std::string&) { return swappable; });
}

TEST(ConfiguratorMerge, AComponentPropertyOverrideReplacesTheFileEntry) {
  TwoWorks c;
  auto merged = withOverrides(cfg("<properties><property name=\"P\">1</property></properties>"),
                              sets({"C.P=2", "Other.P=3"}), c.name(), c.activities());
  ASSERT_TRUE(merged.ok()) << merged.message();
  ASSERT_EQ(merged->properties.size(), 1u);
  EXPECT_EQ(merged->properties[0].value, "2");
  EXPECT_EQ(merged->properties[0].source.text(), "--set C.P=2");
}

TEST(ConfiguratorMerge, AnActivityOverrideAddsAnEntryForThatActivity) {
  TwoWorks c;
  auto merged =
      withOverrides(cfg(greeting("A", "hi")), sets({"C.B.Period=0.5"}), c.name(), c.activities());
  ASSERT_TRUE(merged.ok()) << merged.message();
  ASSERT_EQ(merged->activities.size(), 2u);
  const star::ActivityEntry& b = merged->activities[1];
  EXPECT_EQ(b.name, "B");
  ASSERT_EQ(b.properties.size(), 1u);
  EXPECT_EQ(b.properties[0].name, "Period");
  EXPECT_EQ(b.properties[0].value, "0.5");
  EXPECT_TRUE(merged->functionalities.empty());
}

TEST(ConfiguratorMerge, AFunctionalityOverrideReachesTheSlotInEveryActivityAndComesLast) {
  TwoWorks c;
  auto merged =
      withOverrides(cfg(greeting("A", "from the file", "startest_other_plugin")),
                    sets({"C.Greeter.Greeting=from the command line"}), c.name(), c.activities());
  ASSERT_TRUE(merged.ok()) << merged.message();
  ASSERT_EQ(merged->functionalities.size(), 1u);
  EXPECT_EQ(merged->functionalities[0].name, "Greeter");
  EXPECT_TRUE(merged->functionalities[0].plugin.empty());

  const auto a = slotConfig(merged.value(), c.a, c.a.greeter);
  EXPECT_EQ(a.plugin, "startest_other_plugin");  // the file named it; the override did not
  EXPECT_EQ(a.pluginSource.file, "C.xml");
  ASSERT_EQ(a.entries.size(), 2u);
  const auto aProps = mergedProperties(a.entries);
  ASSERT_EQ(aProps.size(), 1u);
  EXPECT_EQ(aProps[0].value, "from the command line");

  const auto b = slotConfig(merged.value(), c.b, c.b.greeter);
  EXPECT_EQ(b.plugin, "startest_greeter_plugin");  // the code's default
  EXPECT_EQ(b.pluginSource.file, "C.xml (default of C.B)");
  ASSERT_EQ(b.entries.size(), 1u);
  EXPECT_EQ(b.entries[0]->properties.at(0).value, "from the command line");
}

TEST(ConfiguratorMerge, AnUnknownOwnerNamesWhatTheComponentHas) {
  TwoWorks c;
  auto merged = withOverrides(cfg(""), sets({"C.Nope.X=1"}), c.name(), c.activities());
  ASSERT_FALSE(merged.ok());
  EXPECT_THAT(merged.message(), HasSubstr("--set C.Nope.X=1"));
  EXPECT_THAT(merged.message(), HasSubstr("no activity or functionality 'Nope'"));
  EXPECT_THAT(merged.message(), HasSubstr("(it has: A, Greeter, B, Greeter)"));
}

TEST(ConfiguratorReload, AnUnchangedCfgChangesNothing) {
  TwoWorks c;
  const ComponentConfig same =
      cfg("<properties><property name=\"P\">1</property></properties>" + greeting("A", "hi"));
  const ReloadPlan p = plan(c, same, same);
  EXPECT_TRUE(p.swaps.empty());
  EXPECT_TRUE(p.needRestart.empty());
  EXPECT_TRUE(p.complete);
}

TEST(ConfiguratorReload, PropertiesInAnotherOrderAreNoChange) {
  TwoWorks c;
  const ReloadPlan p = plan(c,
                            cfg("<properties><property name=\"P\">1</property>"
                                "<property name=\"Q\">2</property></properties>"),
                            cfg("<properties><property name=\"Q\">2</property>"
                                "<property name=\"P\">1</property></properties>"));
  EXPECT_TRUE(p.needRestart.empty());
}

TEST(ConfiguratorReload, AChangedFunctionalityPropertyIsSwappedInItsActivityOnly) {
  TwoWorks c;
  const ReloadPlan p = plan(c, cfg(greeting("A", "hi")), cfg(greeting("A", "ho")));
  ASSERT_EQ(p.swaps.size(), 1u);
  EXPECT_EQ(p.swaps[0].activity, "A");
  EXPECT_EQ(p.swaps[0].entry.name, "Greeter");
  EXPECT_EQ(p.swaps[0].entry.plugin, "startest_greeter_plugin");
  ASSERT_EQ(p.swaps[0].entry.properties.size(), 1u);
  EXPECT_EQ(p.swaps[0].entry.properties[0].value, "ho");
  EXPECT_TRUE(p.needRestart.empty());
  EXPECT_TRUE(p.complete);
}

TEST(ConfiguratorReload, AComponentLevelChangeSwapsTheSlotOfEveryActivity) {
  TwoWorks c;
  const ReloadPlan p =
      plan(c, cfg(""),
           cfg("<functionalities><functionality name=\"Greeter\"><property name=\"Greeting\">"
               "hey</property></functionality></functionalities>"));
  ASSERT_EQ(p.swaps.size(), 2u);
  EXPECT_EQ(p.swaps[0].activity, "A");
  EXPECT_EQ(p.swaps[1].activity, "B");
}

TEST(ConfiguratorReload, AnotherPluginIsSwappedWithTheSameProperties) {
  TwoWorks c;
  const ReloadPlan p =
      plan(c, cfg(greeting("B", "hi")), cfg(greeting("B", "hi", "startest_other_plugin")));
  ASSERT_EQ(p.swaps.size(), 1u);
  EXPECT_EQ(p.swaps[0].activity, "B");
  EXPECT_EQ(p.swaps[0].entry.plugin, "startest_other_plugin");
}

TEST(ConfiguratorReload, AFunctionalityThatIsNotSwappableWaitsForARestart) {
  TwoWorks c;
  const ReloadPlan p = plan(c, cfg(greeting("A", "hi")), cfg(greeting("A", "ho")), false);
  EXPECT_TRUE(p.swaps.empty());
  EXPECT_THAT(p.needRestart,
              ElementsAre("C.A.Greeter: plugin or properties (not swapped at run time)"));
  EXPECT_FALSE(p.complete);
}

TEST(ConfiguratorReload, PropertiesAndPortsAreNamedAsNeedingARestart) {
  TwoWorks c;
  const ReloadPlan p =
      plan(c,
           cfg("<properties><property name=\"P\">1</property></properties>"
               "<activity name=\"A\"><properties><property name=\"Period\">0.01</property>"
               "</properties><publishers><publisher name=\"out\" topic=\"t1\"/></publishers>"
               "</activity>"),
           cfg("<properties><property name=\"P\">2</property></properties>"
               "<activity name=\"A\"><properties><property name=\"Period\">0.02</property>"
               "</properties><publishers><publisher name=\"out\" topic=\"t2\"/></publishers>"
               "</activity><activity name=\"B\"><properties><property name=\"Period\">0.5"
               "</property></properties></activity>"));
  EXPECT_TRUE(p.swaps.empty());
  EXPECT_THAT(p.needRestart, ElementsAre("C: component properties", "C.A: properties", "C.A: ports",
                                         "C.B: properties"));
  EXPECT_TRUE(p.complete);  // no functionality waits: the record may move on
}

TEST(ConfiguratorReload, AChangedInputFileIsSwappedThoughNoPropertyChanged) {
  TwoWorks c;
  const std::string path = ::testing::TempDir() + "/star_configurator_input.xml";
  std::ofstream(path) << "<scene/>";
  c.a.greeter.setInputs({{path, "<scene/>"}});  // as a configureHook() that read it would leave it
  const ComponentConfig same = cfg(greeting("A", "hi"));
  EXPECT_TRUE(plan(c, same, same).swaps.empty());
  std::ofstream(path) << "<scene><box/></scene>";
  const ReloadPlan p = plan(c, same, same);
  ASSERT_EQ(p.swaps.size(), 1u);
  EXPECT_EQ(p.swaps[0].activity, "A");
  std::remove(path.c_str());
}

TEST(ConfiguratorReload, TheRecordTakesTheNewFunctionalitiesAndKeepsTheRest) {
  ComponentConfig applied =
      cfg("<properties><property name=\"P\">1</property></properties>" + greeting("A", "hi"));
  const ComponentConfig next =
      cfg("<properties><property name=\"P\">2</property></properties>" + greeting("A", "ho") +
          "<activity name=\"B\"><properties><property name=\"Period\">0.5</property>"
          "</properties></activity>" +
          "<functionalities><functionality name=\"Greeter\"/></functionalities>");
  recordReload(applied, next);
  EXPECT_EQ(applied.properties.at(0).value, "1");  // read at configure only: still the old
  ASSERT_EQ(applied.activities.size(), 2u);
  EXPECT_EQ(applied.activities[0].functionalities.at(0).properties.at(0).value, "ho");
  EXPECT_EQ(applied.activities[1].name, "B");
  EXPECT_TRUE(applied.activities[1].properties.empty());
  ASSERT_EQ(applied.functionalities.size(), 1u);
  // So the next reload with the same cfg swaps nothing more and still names what waits.
  TwoWorks c;
  const ReloadPlan again = plan(c, applied, next);
  EXPECT_TRUE(again.swaps.empty());
  EXPECT_THAT(again.needRestart, ElementsAre("C: component properties", "C.B: properties"));
}

}  // namespace
