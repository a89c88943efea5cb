// cfg parsing and validation: every error names the file, the line and the key.
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "ConfigComponent.hpp"
#include "TestSupport.hpp"

namespace {

using star::Status;
using ::testing::HasSubstr;
using ::testing::Not;

using startest::ConfigComponent;

std::string wrap(const std::string& activityBody,
                 const std::string& componentProps = "<property name=\"Required\">yes</property>") {
  return "<component name=\"Comp\">\n<properties>" + componentProps +
         "</properties>\n<activity name=\"Work\">\n" + activityBody +
         "\n</activity>\n</component>\n";
}

Status configureText(ConfigComponent& c, const std::string& xml,
                     const std::vector<std::string>& sets = {}) {
  star::SimulatedClock clock;
  star::Runtime runtime(clock, startest::testLoader());
  auto cfg = star::parseComponentConfigText(xml, "cfg/Comp.xml");
  if (!cfg) return cfg.status();
  std::vector<star::Override> overrides;
  for (const auto& s : sets) {
    auto o = star::parseOverride(s);
    if (!o) return o.status();
    overrides.push_back(o.value());
  }
  Status s = c.configure(cfg.value(), overrides, runtime);
  c.cleanup();
  return s;
}

TEST(Config, ValidFileSetsEveryType) {
  ConfigComponent c;
  star::SimulatedClock clock;
  star::Runtime runtime(clock, startest::testLoader());
  auto cfg = startest::cfgFromText(
      wrap("<properties><property name=\"Gain\">2.5</property><property name=\"Count\">7</property>"
           "<property name=\"Target\">0.1 0.2 0.3 0 1.5 -1</property>"
           "<property name=\"Weights\">1 2 3</property><property name=\"Label\"> abc </property>"
           "<property name=\"Enabled\">true</property>"
           "<property name=\"Path\">1 2 3 0 0 0; 4 5 6 0.1 0.2 0.3</property></properties>"
           "<subscribers><subscriber name=\"in\" topic=\"t/in\" "
           "semantics=\"queue(5)\"/></subscribers>"));
  ASSERT_TRUE(c.configure(cfg, {}, runtime).ok());
  EXPECT_DOUBLE_EQ(c.work.gain(), 2.5);
  EXPECT_EQ(c.work.count(), 7);
  EXPECT_DOUBLE_EQ(c.work.target().pitch, 1.5);
  EXPECT_EQ(c.work.weights(), (std::vector<double>{1, 2, 3}));
  EXPECT_EQ(c.work.label(), "abc");
  EXPECT_TRUE(c.work.enabled());
  ASSERT_EQ(c.work.path().size(), 2u);
  EXPECT_DOUBLE_EQ(c.work.path()[1].yaw, 0.3);
  EXPECT_EQ(c.work.in.topic(), "t/in");
  EXPECT_EQ(c.work.in.semantics().depth, 5u);
  c.cleanup();
}

struct BadCase {
  const char* label;
  std::string xml;
  std::vector<std::string> expected;  // substrings of the message
};

void PrintTo(const BadCase& c, std::ostream* os) { *os << c.label; }

class ConfigErrors : public ::testing::TestWithParam<BadCase> {};

TEST_P(ConfigErrors, NameFileLineAndKey) {
  ConfigComponent c;
  Status s = configureText(c, GetParam().xml);
  ASSERT_FALSE(s.ok());
  for (const std::string& e : GetParam().expected) EXPECT_THAT(s.message(), HasSubstr(e));
  EXPECT_EQ(c.state(), star::State::Created);
}

std::string prop(const std::string& k, const std::string& v) {
  return "<properties><property name=\"" + k + "\">" + v + "</property></properties>";
}

INSTANTIATE_TEST_SUITE_P(
    All, ConfigErrors,
    ::testing::Values(
        BadCase{"unknown key",
                wrap(prop("Gian", "1")),
                {"cfg/Comp.xml:4", "unknown property 'Gian'", "Comp.Work"}},
        BadCase{
            "wrong type", wrap(prop("Count", "three")), {"cfg/Comp.xml:4", "'Count'", "integer"}},
        BadCase{
            "out of range", wrap(prop("Gain", "11")), {"cfg/Comp.xml:4", "'Gain'", "out of range"}},
        BadCase{"nan", wrap(prop("Gain", "nan")), {"cfg/Comp.xml:4", "'Gain'", "NaN"}},
        BadCase{"overflow",
                wrap(prop("Gain", "1e999")),
                {"cfg/Comp.xml:4", "'Gain'", "beyond the largest double"}},
        BadCase{"underflow to 0",
                wrap(prop("Gain", "1e-400")),
                {"cfg/Comp.xml:4", "'Gain'", "too small: it rounds to 0"}},
        BadCase{"inf in pose",
                wrap(prop("Target", "0 0 inf 0 0 0")),
                {"cfg/Comp.xml:4", "'Target'", "finite"}},
        BadCase{"short pose",
                wrap(prop("Target", "0 0 1")),
                {"cfg/Comp.xml:4", "'Target'", "expected 6 numbers"}},
        BadCase{"bad pose in list",
                wrap(prop("Path", "0 0 0 0 0 0; 1 2")),
                {"cfg/Comp.xml:4", "'Path'", "pose 2"}},
        BadCase{"wrong size",
                wrap(prop("Weights", "1 2")),
                {"cfg/Comp.xml:4", "'Weights'", "expected 3 values"}},
        BadCase{"bad bool",
                wrap(prop("Enabled", "yes")),
                {"cfg/Comp.xml:4", "'Enabled'", "true or false"}},
        BadCase{"missing required", wrap("", ""), {"cfg/Comp.xml", "required property 'Required'"}},
        BadCase{"malformed xml",
                "<component name=\"Comp\">\n<properties>\n</component>",
                {"cfg/Comp.xml:", "malformed XML"}},
        BadCase{"unknown activity",
                "<component name=\"Comp\">\n<activity name=\"Wrok\"/>\n<properties><property "
                "name=\"Required\">x</property></properties></component>",
                {"cfg/Comp.xml:2", "unknown activity 'Wrok'", "Work"}},
        BadCase{"unknown element",
                wrap("<propertys/>"),
                {"cfg/Comp.xml:4", "unknown element <propertys>"}},
        BadCase{"unknown attribute",
                wrap("<subscribers><subscriber name=\"in\" topik=\"x\"/></subscribers>"),
                {"cfg/Comp.xml:4", "unknown attribute 'topik'"}},
        BadCase{"unknown port",
                wrap("<publishers><publisher name=\"outt\" topic=\"x\"/></publishers>"),
                {"cfg/Comp.xml:4", "no publisher 'outt'"}},
        BadCase{"bad semantics",
                wrap("<subscribers><subscriber name=\"in\" semantics=\"queue(0)\"/></subscribers>"),
                {"cfg/Comp.xml:4", "'in'", "queue(N)"}},
        BadCase{"unknown transport",
                wrap("<subscribers><subscriber name=\"in\" transport=\"zmq\"/></subscribers>"),
                {"cfg/Comp.xml:4", "unknown transport 'zmq'", "Comp.Work.in"}},
        // Found by fuzzing: a folder was read as a file and called "malformed XML", line 0.
        BadCase{"plugin cfg is a folder",
                wrap("<functionalities><functionality name=\"Kin\" cfg=\"" STAR_SOURCE_DIR
                     "/cfg/plugins\"/></functionalities>"),
                {"cfg/Comp.xml:4", "functionality 'Kin'", "/cfg/plugins' is not a file"}},
        BadCase{"spin window out of range",
                wrap(prop("SpinWindow", "-0.001")),
                {"cfg/Comp.xml:4", "'SpinWindow'", "out of range"}},
        BadCase{"bad initial",
                wrap("<subscribers><subscriber name=\"in\" initial=\"first\"/></subscribers>"),
                {"cfg/Comp.xml:4", "'in'", "'none' or 'last', got 'first'"}},
        BadCase{"duplicate key",
                wrap("<properties><property name=\"Gain\">1</property>\n<property "
                     "name=\"Gain\">2</property></properties>"),
                {"cfg/Comp.xml:5", "given twice"}},
        BadCase{"wrong component",
                "<component name=\"Other\"/>",
                {"cfg/Comp.xml:1", "'Other'", "'Comp'"}},
        BadCase{
            "unknown functionality",
            wrap("<functionalities><functionality name=\"Kin\" plugin=\"x\"/></functionalities>"),
            {"cfg/Comp.xml:4", "no functionality 'Kin'"}}),
    [](const auto& info) {
      std::string n = info.param.label;
      for (char& ch : n)
        if (!isalnum(static_cast<unsigned char>(ch))) ch = '_';
      return n;
    });

TEST(Config, MissingFileIsAnError) {
  auto cfg = star::parseComponentConfig("/nonexistent/Comp.xml");
  ASSERT_FALSE(cfg.ok());
  EXPECT_THAT(cfg.message(), HasSubstr("/nonexistent/Comp.xml"));
}

TEST(Config, FileErrorsCarryTheRealPathAndLine) {
  const std::string path = ::testing::TempDir() + "/star_cfg_line.xml";
  std::ofstream(path) << "<component name=\"Comp\">\n\n\n  <propertiez/>\n</component>\n";
  auto cfg = star::parseComponentConfig(path);
  ASSERT_FALSE(cfg.ok());
  EXPECT_THAT(cfg.message(), HasSubstr(path + ":4"));
}

TEST(Overrides, ApplyWithTheSameValidation) {
  ConfigComponent c;
  star::SimulatedClock clock;
  star::Runtime runtime(clock, startest::testLoader());
  auto cfg = startest::cfgFromText(wrap(prop("Gain", "1")));
  auto o1 = star::parseOverride("Comp.Work.Gain=3.5");
  auto o2 = star::parseOverride("Comp.Required=from-cli");
  ASSERT_TRUE(o1.ok() && o2.ok());
  ASSERT_TRUE(c.configure(cfg, {o1.value(), o2.value()}, runtime).ok());
  EXPECT_DOUBLE_EQ(c.work.gain(), 3.5);
  EXPECT_EQ(c.required(), "from-cli");
  c.cleanup();
}

TEST(Overrides, InvalidValuesAndPathsAreRefused) {
  struct Case {
    std::string set;
    std::string expected;
  };
  for (const Case& k :
       {Case{"Comp.Work.Gain=abc", "--set Comp.Work.Gain=abc"}, Case{"Comp.Work.Gain=nan", "NaN"},
        Case{"Comp.Work.Gain=20", "out of range"},
        Case{"Comp.Work.Nope=1", "unknown property 'Nope'"},
        Case{"Comp.Nope.Gain=1", "no activity or functionality 'Nope'"},
        Case{"Comp.Gain", "expected Component.Property=VALUE"},
        Case{"Comp=1", "expected Component.Property"}, Case{"Comp..Gain=1", "empty name"}}) {
    ConfigComponent c;
    Status s = configureText(c, wrap(""), {k.set});
    ASSERT_FALSE(s.ok()) << k.set;
    EXPECT_THAT(s.message(), HasSubstr(k.expected)) << k.set;
  }
}

// A message type without a star::TopicTypeName specialisation.
struct Count {
  int n = 0;
};

TEST(Topics, TypeMismatchIsAConfigureErrorNamingBothPortsAndTheirTypes) {
  class IntActivity final : public star::SporadicActivity {
   public:
    explicit IntActivity(star::StarComponent& c) : SporadicActivity(c, "Ints") {
      registerSubscriber(in);
    }
    star::VSubscriber<Count> in{"in"};
  };
  class IntComponent final : public star::StarComponent {
   public:
    IntActivity a{*this};
  };
  star::SimulatedClock clock;
  star::Runtime runtime(clock, startest::testLoader());
  ConfigComponent producer;
  ASSERT_TRUE(
      producer
          .configure(startest::cfgFromText(wrap(
                         "<publishers><publisher name=\"out\" topic=\"shared\"/></publishers>")),
                     {}, runtime)
          .ok());
  IntComponent consumer;
  consumer.setName("Consumer");
  Status s = consumer.configure(
      startest::cfgFromText("<component name=\"Consumer\"><activity name=\"Ints\"><subscribers>"
                            "<subscriber name=\"in\" topic=\"shared\"/></subscribers></activity>"
                            "</component>"),
      {}, runtime);
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(s.message(), HasSubstr("Consumer.Ints.in"));
  EXPECT_THAT(s.message(), HasSubstr("Comp.Work.out"));
  EXPECT_THAT(s.message(), HasSubstr("'shared'"));
  // The types as written in C++, not as mangled by the compiler, and how to name one.
  EXPECT_THAT(s.message(), HasSubstr("carries (anonymous namespace)::Count but"));
  EXPECT_THAT(s.message(), HasSubstr("carries double"));
  EXPECT_THAT(s.message(), HasSubstr("specialising star::TopicTypeName<T>"));
  producer.cleanup();
}

TEST(Config, FindConfigFileSearchesStarCfgPath) {
  auto found = star::findConfigFile("examples/Ticker.xml", {STAR_SOURCE_DIR "/cfg"});
  ASSERT_TRUE(found.ok()) << found.message();
  auto missing = star::findConfigFile("nothing-here.xml", {"/tmp/a", "/tmp/b/"});
  ASSERT_FALSE(missing.ok());
  EXPECT_THAT(missing.message(), HasSubstr("/tmp/a/nothing-here.xml"));
  EXPECT_THAT(missing.message(), HasSubstr("/tmp/b/nothing-here.xml"));
  EXPECT_THAT(missing.message(), Not(HasSubstr("//")));
}

// docs/configuration.md: the working directory first, then STAR_CFG_PATH, then the folders
// around the including file; a miss names every folder searched, the working directory too.
TEST(Config, FindConfigFileLooksInTheWorkingDirectoryFirstAndNamesItWhenMissing) {
  const std::string name = "star_cfg_search_order.xml";
  const std::string other = ::testing::TempDir() + "/star_cfg_search_order";
  std::filesystem::create_directories(other);
  std::ofstream(other + "/" + name) << "<component name=\"C\"/>";
  auto elsewhere = star::findConfigFile(name, {other});
  ASSERT_TRUE(elsewhere.ok()) << elsewhere.message();
  EXPECT_EQ(elsewhere.value(), other + "/" + name);
  std::ofstream(name) << "<component name=\"C\"/>";
  auto here = star::findConfigFile(name, {other});
  std::remove(name.c_str());
  ASSERT_TRUE(here.ok()) << here.message();
  EXPECT_EQ(here.value(), name);

  char cwd[4096];
  ASSERT_NE(getcwd(cwd, sizeof cwd), nullptr);
  auto missing = star::findConfigFile("nothing-here.xml", {other});
  ASSERT_FALSE(missing.ok());
  EXPECT_THAT(missing.message(),
              HasSubstr("(searched " + std::string(cwd) + "/nothing-here.xml, "));
  EXPECT_THAT(missing.message(), HasSubstr(other + "/nothing-here.xml"));
}

// A deployment's layer over a cfg: what each kind of entry keeps and what it replaces.
TEST(Config, MergeReplacesByNameAndAPluginChangeDropsTheOldPluginsProperties) {
  auto base = star::parseComponentConfigText(
      "<component name=\"C\"><properties><property name=\"A\">1</property></properties>"
      "<functionalities><functionality name=\"K\" plugin=\"first\">"
      "<property name=\"OnlyForFirst\">x</property></functionality></functionalities>"
      "<activity name=\"Work\"><properties><property name=\"Gain\">2</property></properties>"
      "<subscribers><subscriber name=\"in\" topic=\"t\" semantics=\"queue(4)\"/></subscribers>"
      "<functionalities><functionality name=\"F\" plugin=\"p\">"
      "<property name=\"Keep\">k</property><property name=\"Change\">old</property>"
      "</functionality></functionalities></activity></component>",
      "base.xml");
  auto layer = star::parseComponentConfigText(
      "<component name=\"C\"><properties><property name=\"B\">3</property></properties>"
      "<functionalities><functionality name=\"K\" plugin=\"second\"/></functionalities>"
      "<activity name=\"Work\"><properties><property name=\"Gain\">5</property></properties>"
      "<subscribers><subscriber name=\"in\" transport=\"ros\"/></subscribers>"
      "<functionalities><functionality name=\"F\">"
      "<property name=\"Change\">new</property></functionality></functionalities></activity>"
      "<activity name=\"Other\"/></component>",
      "layer.xml");
  ASSERT_TRUE(base.ok() && layer.ok());
  star::ComponentConfig c = base.value();
  star::mergeConfig(c, layer.value());
  ASSERT_EQ(c.properties.size(), 2u);
  EXPECT_EQ(c.properties[0].value, "1");
  EXPECT_EQ(c.properties[1].value, "3");
  ASSERT_EQ(c.functionalities.size(), 1u);
  EXPECT_EQ(c.functionalities[0].plugin, "second");
  EXPECT_TRUE(c.functionalities[0].properties.empty());  // OnlyForFirst went with its plugin
  ASSERT_EQ(c.activities.size(), 2u);
  const star::ActivityEntry& work = c.activities[0];
  EXPECT_EQ(work.properties.at(0).value, "5");
  EXPECT_EQ(work.properties.at(0).source.file, "layer.xml");
  const star::PortEntry& in = work.subscribers.at(0);
  EXPECT_EQ(in.topic, "t");
  EXPECT_EQ(in.semantics, "queue(4)");
  EXPECT_EQ(in.transport, "ros");
  EXPECT_EQ(in.source.file, "layer.xml");
  const star::FunctionalityEntry& f = work.functionalities.at(0);
  EXPECT_EQ(f.plugin, "p");  // no plugin in the layer: the entry stays, properties merge
  ASSERT_EQ(f.properties.size(), 2u);
  EXPECT_EQ(f.properties[0].value, "k");
  EXPECT_EQ(f.properties[1].value, "new");
  EXPECT_EQ(c.activities[1].name, "Other");  // new: configure() says if there is none
}

// A subnormal is a finite number like any other (strtod's ERANGE for it once made it "not
// finite"); past the largest double and what rounds to 0 are refused, each saying which.
TEST(PropertyNumbers, ASubnormalIsTakenAndOverflowAndUnderflowAreNamed) {
  double v = 0;
  ASSERT_TRUE(star::PropertyCodec<double>::parse("1e-310", v).ok());
  EXPECT_GT(v, 0.0);
  EXPECT_LT(v, 1e-300);
  EXPECT_THAT(star::PropertyCodec<double>::parse("-1e999", v).message(),
              ::testing::HasSubstr("beyond the largest double"));
  EXPECT_THAT(star::PropertyCodec<double>::parse("1e-400", v).message(),
              ::testing::HasSubstr("too small"));
}

}  // namespace
