// The plugin loader, with real plugins built as shared libraries.
#include <elf.h>
#include <link.h>
#include <sys/stat.h>

#include <cstring>
#include <fstream>
#include <iterator>

#include <mutex>
#include <thread>

#include "TestSupport.hpp"
#include "plugins/Greeter.hpp"

namespace {

using ::testing::HasSubstr;

bool libraryIsLoaded(const std::string& fragment) {
  struct Search {
    std::string fragment;
    bool found = false;
  } search{fragment};
  dl_iterate_phdr(
      [](dl_phdr_info* info, size_t, void* data) {
        auto* s = static_cast<Search*>(data);
        if (info->dlpi_name && std::string(info->dlpi_name).find(s->fragment) != std::string::npos)
          s->found = true;
        return 0;
      },
      &search);
  return search.found;
}

TEST(PluginLoader, CreatesAnObjectAndKeepsItsLibraryLoadedWhileItLives) {
  std::shared_ptr<startest::Greeter> greeter;
  {
    star::PluginLoader loader = startest::testLoader();
    auto g = loader.create<startest::Greeter>("startest_greeter_plugin");
    ASSERT_TRUE(g.ok()) << g.message();
    greeter = g.value();
  }  // the loader is gone; the object keeps the library
  EXPECT_TRUE(libraryIsLoaded("libstartest_greeter_plugin.so"));
  EXPECT_EQ(greeter->greet("arm"), "hello, arm");
  greeter.reset();
  EXPECT_FALSE(libraryIsLoaded("libstartest_greeter_plugin.so"));
}

TEST(PluginLoader, MissingLibrarySaysWhereItLooked) {
  star::PluginLoader loader({"/nonexistent/a", "/nonexistent/b"});
  auto g = loader.create<startest::Greeter>("no_such_plugin");
  ASSERT_FALSE(g.ok());
  EXPECT_THAT(g.message(), HasSubstr("libno_such_plugin.so not found"));
  EXPECT_THAT(g.message(), HasSubstr("/nonexistent/a/libno_such_plugin.so"));
  EXPECT_THAT(g.message(), HasSubstr("/nonexistent/b/libno_such_plugin.so"));
}

TEST(PluginLoader, EmptySearchPathIsExplained) {
  star::PluginLoader loader({});
  auto g = loader.create<startest::Greeter>("startest_greeter_plugin");
  ASSERT_FALSE(g.ok());
  EXPECT_THAT(g.message(), HasSubstr("STAR_PLUGIN_PATH is empty"));
}

TEST(PluginLoader, MissingSymbolIsRefused) {
  star::PluginLoader loader = startest::testLoader();
  auto g = loader.create<startest::Greeter>("startest_no_export_plugin");
  ASSERT_FALSE(g.ok());
  EXPECT_THAT(g.message(), HasSubstr("no symbol 'star_plugin_export'"));
  EXPECT_THAT(g.message(), HasSubstr(std::string(STAR_TEST_PLUGIN_DIR)));
  EXPECT_FALSE(libraryIsLoaded("libstartest_no_export_plugin.so"));
}

TEST(PluginLoader, AbiMismatchIsRefused) {
  star::PluginLoader loader = startest::testLoader();
  auto g = loader.create<startest::Greeter>("startest_bad_abi_plugin");
  ASSERT_FALSE(g.ok());
  EXPECT_THAT(g.message(), HasSubstr("ABI 999"));
  EXPECT_THAT(g.message(), HasSubstr("ABI " + std::to_string(star::kPluginAbiVersion)));
}

TEST(PluginLoader, WrongInterfaceIsRefused) {
  star::PluginLoader loader = startest::testLoader();
  auto g = loader.create<startest::Greeter>("startest_other_interface_plugin");
  ASSERT_FALSE(g.ok());
  EXPECT_THAT(g.message(), HasSubstr("implements 'startest::Other'"));
  EXPECT_THAT(g.message(), HasSubstr("'startest::Greeter' is needed"));
}

TEST(PluginLoader, PathsInNamesAreRefused) {
  star::PluginLoader loader = startest::testLoader();
  EXPECT_FALSE(loader.create<startest::Greeter>("../evil").ok());
  EXPECT_FALSE(loader.create<startest::Greeter>("").ok());
}

// Damaged copies of a real plugin: dlopen would map a truncated one beyond the file's end and
// die of SIGBUS (this test process with it), so the loader must refuse each before dlopen,
// naming the file and what is wrong. The undamaged copy still loads.
TEST(PluginLoader, TruncatedAndCorruptedLibrariesAreRefusedBeforeDlopen) {
  std::ifstream in(STAR_TEST_PLUGIN_DIR "/libstartest_greeter_plugin.so", std::ios::binary);
  const std::string good((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_GT(good.size(), 8000u);
  Elf64_Ehdr header{};
  std::memcpy(&header, good.data(), sizeof header);
  auto withHeader = [&](auto change) {
    Elf64_Ehdr h = header;
    change(h);
    std::string s = good;
    std::memcpy(s.data(), &h, sizeof h);
    return s;
  };
  auto firstLoad = [&]() -> size_t {
    for (size_t i = 0; i < header.e_phnum; ++i) {
      Elf64_Phdr p{};
      const size_t at = header.e_phoff + i * sizeof p;
      std::memcpy(&p, good.data() + at, sizeof p);
      if (p.p_type == PT_LOAD && p.p_filesz > 0) return at;
    }
    return 0;
  };
  std::string hugeSegment = good;
  {
    const size_t at = firstLoad();
    ASSERT_NE(at, 0u);
    Elf64_Phdr p{};
    std::memcpy(&p, hugeSegment.data() + at, sizeof p);
    p.p_filesz = p.p_memsz = good.size() * 4;
    std::memcpy(hugeSegment.data() + at, &p, sizeof p);
  }
  struct Case {
    std::string what, bytes, expected;
  };
  const std::vector<Case> cases = {
      {"first 4000 bytes", good.substr(0, 4000), "beyond the end of the file"},
      {"first half", good.substr(0, good.size() / 2), "beyond the end of the file"},
      {"all but the last byte", good.substr(0, good.size() - 1),
       "section header table lies beyond"},
      {"100 bytes", good.substr(0, 100), "beyond the end of the file"},
      {"10 bytes", good.substr(0, 10), "shorter than an ELF header"},
      {"empty", "", "shorter than an ELF header"},
      {"text", std::string(200, 'x'), "not an ELF file"},
      {"bad magic", withHeader([](Elf64_Ehdr& h) { h.e_ident[1] = 'X'; }), "not an ELF file"},
      {"32-bit class", withHeader([](Elf64_Ehdr& h) { h.e_ident[EI_CLASS] = ELFCLASS32; }),
       "32-bit"},
      {"executable", withHeader([](Elf64_Ehdr& h) { h.e_type = ET_EXEC; }), "not a shared library"},
      {"other machine", withHeader([](Elf64_Ehdr& h) { h.e_machine = EM_SPARC; }),
       "another processor"},
      {"header table far away", withHeader([](Elf64_Ehdr& h) { h.e_phoff = 1u << 30; }),
       "program header table lies beyond"},
      {"too many headers", withHeader([](Elf64_Ehdr& h) { h.e_phnum = 60000; }),
       "program header table lies beyond"},
      {"wrong header size", withHeader([](Elf64_Ehdr& h) { h.e_phentsize = 7; }),
       "program header table is corrupted"},
      {"segment beyond the end", hugeSegment, "beyond the end of the file"},
      {"intact copy", good, ""},
  };
  int n = 0;
  for (const Case& c : cases) {
    const std::string dir = ::testing::TempDir() + "/damaged_plugin_" + std::to_string(n++);
    mkdir(dir.c_str(), 0755);
    const std::string file = dir + "/libstartest_greeter_plugin.so";
    std::ofstream(file, std::ios::binary | std::ios::trunc) << c.bytes;
    star::PluginLoader loader({dir});
    auto g = loader.create<startest::Greeter>("startest_greeter_plugin");
    if (c.expected.empty()) {
      ASSERT_TRUE(g.ok()) << c.what << ": " << g.message();
      EXPECT_EQ(g.value()->greet("arm"), "hello, arm");
      continue;
    }
    ASSERT_FALSE(g.ok()) << c.what << " was loaded";
    EXPECT_THAT(g.message(), HasSubstr(file)) << c.what;
    EXPECT_THAT(g.message(), HasSubstr("before loading it")) << c.what;
    EXPECT_THAT(g.message(), HasSubstr(c.expected)) << c.what;
  }
}

// A functionality slot filled from the cfg, with the plugin's own properties.
class UsesGreeter final : public star::SporadicActivity {
 public:
  explicit UsesGreeter(star::StarComponent& c) : SporadicActivity(c, "Greeting") {
    registerFunctionality(greeter);
  }
  star::VFunctionality<startest::Greeter> greeter{"Greeter", "startest_greeter_plugin"};
};
class GreeterComponent final : public star::StarComponent {
 public:
  GreeterComponent() { setName("G"); }
  UsesGreeter a{*this};
};

TEST(Functionality, PluginGetsItsPropertiesFromCfgAndOverrides) {
  star::SimulatedClock clock;
  star::Runtime runtime(clock, startest::testLoader());
  GreeterComponent c;
  auto cfg = startest::cfgFromText(
      "<component name=\"G\"><activity name=\"Greeting\"><functionalities>"
      "<functionality name=\"Greeter\" plugin=\"startest_greeter_plugin\">"
      "<property name=\"Greeting\">ciao</property></functionality></functionalities>"
      "</activity></component>");
  ASSERT_TRUE(c.configure(cfg, {}, runtime).ok());
  EXPECT_EQ(c.a.greeter->greet("robot"), "ciao, robot");
  c.cleanup();
  auto o = star::parseOverride("G.Greeter.Greeting=salve");
  ASSERT_TRUE(c.configure(cfg, {o.value()}, runtime).ok());
  EXPECT_EQ(c.a.greeter->greet("robot"), "salve, robot");
  c.cleanup();
}

TEST(Functionality, PluginErrorsNameTheSlotAndThePlugin) {
  struct Case {
    std::string body;
    std::vector<std::string> expected;
  };
  for (const Case& k :
       {Case{"<functionality name=\"Greeter\" plugin=\"startest_other_interface_plugin\"/>",
             {"test.xml:1", "G.Greeter", "startest::Other"}},
        Case{"<functionality name=\"Greeter\" plugin=\"missing_plugin\"/>",
             {"test.xml:1", "G.Greeter", "libmissing_plugin.so not found"}},
        Case{"<functionality name=\"Greeter\"><property name=\"Greting\">x</property>"
             "</functionality>",
             {"test.xml:1", "unknown property 'Greting'", "startest_greeter_plugin"}},
        Case{"<functionality name=\"Greeter\"><property name=\"FailSetup\">true</property>"
             "</functionality>",
             {"G.Greeter", "configureHook failed", "FailSetup is true"}}}) {
    star::SimulatedClock clock;
    star::Runtime runtime(clock, startest::testLoader());
    GreeterComponent c;
    auto cfg = star::parseComponentConfigText(
        "<component name=\"G\"><activity name=\"Greeting\"><functionalities>" + k.body +
            "</functionalities></activity></component>",
        "test.xml");
    ASSERT_TRUE(cfg.ok());
    star::Status s = c.configure(cfg.value(), {}, runtime);
    ASSERT_FALSE(s.ok()) << k.body;
    for (const auto& e : k.expected) EXPECT_THAT(s.message(), HasSubstr(e)) << k.body;
    EXPECT_FALSE(c.a.greeter);  // nothing stays loaded after a failed configure
  }
}

// Run-time swap: a periodic task asks its greeter twice per cycle; a swap while it runs must
// land between two tasks (never two greetings in one task), once, and stay.
class GreetsEveryPeriod final : public star::PeriodicActivity {
 public:
  explicit GreetsEveryPeriod(star::StarComponent& c) : PeriodicActivity(c, "Greets", 0.01) {
    registerFunctionality(greeter);
  }
  star::VFunctionality<startest::Greeter> greeter{"Greeter", "startest_greeter_plugin"};
  std::vector<std::pair<std::string, std::string>> said;  // guarded by m (read while running)
  mutable std::mutex m;
  bool spread = false;  // set before start

  std::string lastSaid() const {
    std::lock_guard<std::mutex> l(m);
    return said.empty() ? "" : said.back().first;
  }

 protected:
  star::Status updateHook(const star::Cycle& /*cycle*/) override {
    std::string a = greeter->greet("a");
    // Widens the window in which a swap that did not wait for the task's end would show.
    if (spread) std::this_thread::sleep_for(std::chrono::microseconds(200));
    std::string b = greeter->greet("b");
    std::lock_guard<std::mutex> l(m);
    said.emplace_back(std::move(a), std::move(b));
    return star::Status::Ok();
  }
};
class SwapComponent final : public star::StarComponent {
 public:
  SwapComponent() { setName("S"); }
  GreetsEveryPeriod a{*this};
};

star::FunctionalityEntry greeterEntry(const std::string& plugin,
                                      const std::vector<std::pair<std::string, std::string>>& p) {
  star::FunctionalityEntry e{"Greeter", plugin, star::Source{"swap", 0}, {}};
  for (const auto& [k, v] : p) e.properties.push_back({k, v, star::Source{"swap", 0}});
  return e;
}

TEST(Functionality, RunTimeSwapLandsBetweenTwoTasks) {
  star::SimulatedClock clock;
  star::Runtime runtime(clock, startest::testLoader());
  SwapComponent c;
  ASSERT_TRUE(c.configure(startest::cfgFromText("<component name=\"S\"/>"), {}, runtime).ok());
  {
    star::SimulatedClock::Participant me(clock);
    ASSERT_TRUE(c.start().ok());
    me.sleepFor(std::chrono::milliseconds(55));
    const star::Status s =
        c.swapFunctionality(greeterEntry("startest_greeter_plugin", {{"Greeting", "ciao"}}));
    ASSERT_TRUE(s.ok()) << s.message();
    me.sleepFor(std::chrono::milliseconds(50));
  }
  ASSERT_TRUE(c.stop().ok());
  const auto& said = c.a.said;
  ASSERT_GE(said.size(), 10u);
  size_t switched = 0;
  for (size_t i = 0; i < said.size(); ++i) {
    const bool hello = said[i].first == "hello, a";
    EXPECT_EQ(said[i].second, hello ? "hello, b" : "ciao, b") << "task " << i << " saw two plugins";
    if (i > 0 && (said[i - 1].first == "hello, a") != hello) {
      ++switched;
      EXPECT_FALSE(hello) << "task " << i << " went back to the old plugin";
    }
  }
  EXPECT_EQ(switched, 1u);
  EXPECT_EQ(said.front().first, "hello, a");
  EXPECT_EQ(said.back().first, "ciao, a");
  c.cleanup();
}

// The same on the real-time clock, with the task running for real while thirty swaps come from
// another thread: each swap lands between two tasks, in order, and no task sees two plugins.
TEST(Functionality, RepeatedRunTimeSwapsUnderARunningRealtimeTask) {
  star::RealtimeClock clock;
  star::Runtime runtime(clock, startest::testLoader());
  SwapComponent c;
  auto cfg = startest::cfgFromText(
      "<component name=\"S\"><activity name=\"Greets\"><properties>"
      "<property name=\"Period\">0.001</property></properties></activity></component>");
  ASSERT_TRUE(c.configure(cfg, {}, runtime).ok());
  c.a.spread = true;
  ASSERT_TRUE(c.start().ok());
  const int swaps = 30;
  for (int k = 0; k < swaps; ++k) {
    const std::string greeting = "g" + std::to_string(k);
    const star::Status s =
        c.swapFunctionality(greeterEntry("startest_greeter_plugin", {{"Greeting", greeting}}));
    ASSERT_TRUE(s.ok()) << s.message();
    // Wait for a task to use it (the bound only keeps a broken swap from hanging the test).
    const auto giveUp = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (c.a.lastSaid() != greeting + ", a" && std::chrono::steady_clock::now() < giveUp)
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    ASSERT_EQ(c.a.lastSaid(), greeting + ", a") << "swap " << k << " never reached a task";
  }
  ASSERT_TRUE(c.stop().ok());
  int current = -1;  // index of the greeting in use; "hello" before the first swap
  for (size_t i = 0; i < c.a.said.size(); ++i) {
    const auto& [first, second] = c.a.said[i];
    const std::string prefix = first.substr(0, first.find(','));
    EXPECT_EQ(second, prefix + ", b") << "task " << i << " saw two plugins";
    const int k = prefix == "hello" ? -1 : std::stoi(prefix.substr(1));
    EXPECT_GE(k, current) << "task " << i << " went back to an older plugin";
    current = std::max(current, k);
  }
  EXPECT_EQ(current, swaps - 1);
  c.cleanup();
}

TEST(Functionality, AFailedRunTimeSwapChangesNothing) {
  star::SimulatedClock clock;
  star::Runtime runtime(clock, startest::testLoader());
  GreeterComponent c;
  const star::FunctionalityEntry good =
      greeterEntry("startest_greeter_plugin", {{"Greeting", "salve"}});
  EXPECT_FALSE(c.swapFunctionality(good).ok());  // not configured yet
  ASSERT_TRUE(c.configure(startest::cfgFromText("<component name=\"G\"/>"), {}, runtime).ok());
  struct Case {
    star::FunctionalityEntry entry;
    const char* expected;
  };
  star::FunctionalityEntry noSlot = good;
  noSlot.name = "Kinematics";
  for (const Case& k :
       {Case{greeterEntry("missing_plugin", {}), "libmissing_plugin.so not found"},
        Case{greeterEntry("startest_other_interface_plugin", {}), "startest::Other"},
        Case{greeterEntry("", {{"FailSetup", "true"}}), "FailSetup is true"},
        Case{greeterEntry("", {{"Greting", "x"}}), "unknown property 'Greting'"},
        Case{noSlot, "has no functionality 'Kinematics'"}}) {
    const star::Status s = c.swapFunctionality(k.entry);
    ASSERT_FALSE(s.ok()) << k.expected;
    EXPECT_THAT(s.message(), HasSubstr(k.expected));
    EXPECT_EQ(c.a.greeter->greet("x"), "hello, x");  // the old one is still there, working
  }
  // Not running: a good swap takes effect at once.
  ASSERT_TRUE(c.swapFunctionality(good).ok());
  EXPECT_EQ(c.a.greeter->greet("x"), "salve, x");
  c.cleanup();
}

}  // namespace
