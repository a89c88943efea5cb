// The shipped cfg files set only what differs from the code's defaults
// (docs/configuration.md#what-a-cfg-file-holds): a value written out that equals its default is
// a second source of that default, which the code's default would change behind. Every shipped
// cfg file is read through a deployment that names it (or, for star-deploy --record's
// JointRecorder.xml, on its own), against the very components and plugins it configures.
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "star/Component.hpp"
#include "star/Config.hpp"
#include "star/Deployment.hpp"
#include "star/Plugin.hpp"

namespace {

namespace fs = std::filesystem;

star::PluginLoader& loader() {
  static star::PluginLoader l({STAR_BUILD_LIB_DIR});
  return l;
}

// The entries that set their property to its default, as "FILE:LINE: Owner.Name=value".
// Compared in the property's own text form, so that 0.010, 1e-2 and 0.01 are one value.
void addRepeats(star::PropertySet& set, const std::vector<star::PropertyEntry>& entries,
                const std::string& owner, std::set<std::string>& out) {
  for (const star::PropertyEntry& e : entries) {
    star::PropertyBase* p = set.find(e.name);
    if (!p) {
      out.insert(e.source.text() + ": " + owner + " has no property " + e.name);
      continue;
    }
    if (p->setFromText(e.value) && p->valueText() == p->defaultText())
      out.insert(e.source.text() + ": " + owner + "." + e.name + "=" + e.value + " is the default");
    p->resetToDefault();
  }
}

void addPluginRepeats(const star::FunctionalitySlot& slot, const star::FunctionalityEntry& entry,
                      std::set<std::string>& out) {
  const std::string plugin = entry.plugin.empty() ? slot.defaultPlugin() : entry.plugin;
  auto made = loader().createRaw(plugin, slot.interfaceName());
  if (!made) {
    out.insert(entry.source.text() + ": " + made.message());
    return;
  }
  addRepeats(slot.as(made.value())->properties(), entry.properties, "plugin " + plugin, out);
}

const star::FunctionalitySlot* findSlot(const star::StarComponent& c, const std::string& name) {
  for (const star::VariantActivity* a : c.activities())
    if (const star::FunctionalitySlot* s = a->findFunctionality(name)) return s;
  return nullptr;
}

// Every entry of `cfg` that repeats a default of `library`'s component or of a plugin it names.
std::set<std::string> repeatedDefaults(const star::ComponentConfig& cfg,
                                       const std::string& library) {
  std::set<std::string> out;
  auto made = loader().create<star::StarComponent>(library);
  if (!made) return {made.message()};
  star::StarComponent& c = *made.value();
  addRepeats(c.properties(), cfg.properties, cfg.name, out);
  for (const star::FunctionalityEntry& fe : cfg.functionalities) {
    const star::FunctionalitySlot* slot = findSlot(c, fe.name);
    if (slot) addPluginRepeats(*slot, fe, out);
  }
  for (const star::ActivityEntry& ae : cfg.activities)
    for (star::VariantActivity* a : c.activities()) {
      if (a->name() != ae.name) continue;
      addRepeats(a->properties(), ae.properties, a->name(), out);
      for (const star::FunctionalityEntry& fe : ae.functionalities)
        if (const star::FunctionalitySlot* slot = a->findFunctionality(fe.name))
          addPluginRepeats(*slot, fe, out);
    }
  return out;
}

std::string lines(const std::set<std::string>& all) {
  std::string s;
  for (const std::string& l : all) s += "\n  " + l;
  return s;
}

const std::string kCfg = STAR_SOURCE_DIR "/cfg";

// The files the deployments read, each with the library of the component it configures.
struct Reached {
  std::set<std::string> files;  // canonical paths
  std::set<std::string> repeats;
  // plugin -> the library of a component that uses it, and the slot's name
  std::map<std::string, std::pair<std::string, std::string>> plugins;
};

Reached readThroughEveryDeployment() {
  Reached r;
  for (const auto& d : fs::directory_iterator(kCfg + "/deployments")) {
    auto spec = star::parseDeployment(d.path().string());
    EXPECT_TRUE(spec.ok()) << spec.message();
    if (!spec) continue;
    for (const auto& entry : spec->components) {
      auto layered = star::componentConfig(spec.value(), entry);
      EXPECT_TRUE(layered.ok()) << layered.message();
      if (!layered) continue;
      auto file = star::findConfigFile(entry.cfg, star::foldersAround(spec->file));
      auto alone = star::parseComponentConfig(file.value());
      // The framework example's two cfg files write out Ticker's Count and Printer's Expect,
      // which must agree, so that the pair is seen where the example is read.
      if (fs::canonical(file.value()).parent_path().filename() != "examples")
        for (const auto& cfg : {layered.value(), alone.value()})
          for (const std::string& repeat : repeatedDefaults(cfg, entry.library))
            r.repeats.insert(repeat);
      r.files.insert(fs::canonical(file.value()).string());
      // Where each plugin is used: a plugin cfg file is checked against that slot.
      std::vector<const star::FunctionalityEntry*> slots;
      for (const auto& fe : layered->functionalities) slots.push_back(&fe);
      for (const auto& ae : layered->activities)
        for (const auto& fe : ae.functionalities) slots.push_back(&fe);
      for (const auto* fe : slots)
        if (!fe->plugin.empty()) r.plugins[fe->plugin] = {entry.library, fe->name};
    }
  }
  return r;
}

TEST(ShippedCfg, EveryDeploymentsCfgSetsOnlyWhatDiffersFromTheDefaults) {
  const Reached r = readThroughEveryDeployment();
  EXPECT_TRUE(r.repeats.empty()) << "values equal to the code's defaults:" << lines(r.repeats);
}

TEST(ShippedCfg, TheRecordersCfgSetsOnlyWhatDiffersFromTheDefaults) {
  auto cfg = star::parseComponentConfig(kCfg + "/JointRecorder.xml");
  ASSERT_TRUE(cfg.ok()) << cfg.message();
  const auto repeats = repeatedDefaults(cfg.value(), "joint_recorder");
  EXPECT_TRUE(repeats.empty()) << "values equal to the code's defaults:" << lines(repeats);
}

// A new cfg file no deployment reads would escape the test above.
TEST(ShippedCfg, EveryComponentCfgFileIsReadByADeployment) {
  const Reached r = readThroughEveryDeployment();
  for (const std::string& folder : {kCfg, kCfg + "/examples"})
    for (const auto& f : fs::directory_iterator(folder)) {
      if (f.path().extension() != ".xml" || f.path().filename() == "JointRecorder.xml") continue;
      EXPECT_TRUE(r.files.count(fs::canonical(f.path()).string())) << f.path();
    }
}

// Each plugin cfg file on its own (a deployment may override what it gives), against the slot
// of a component that uses its plugin.
TEST(ShippedCfg, EveryPluginCfgSetsOnlyWhatDiffersFromTheDefaults) {
  const Reached r = readThroughEveryDeployment();
  for (const auto& f : fs::directory_iterator(kCfg + "/plugins")) {
    auto cfg = star::parseFunctionalityConfig(f.path().string());
    ASSERT_TRUE(cfg.ok()) << cfg.message();
    const auto used = r.plugins.find(cfg->plugin);
    ASSERT_NE(used, r.plugins.end()) << f.path() << ": no shipped deployment uses " << cfg->plugin;
    star::ComponentConfig holder;
    holder.functionalities.push_back(star::FunctionalityEntry{
        used->second.second, cfg->plugin, star::Source{f.path().string(), 0}, cfg->properties});
    const auto repeats = repeatedDefaults(holder, used->second.first);
    EXPECT_TRUE(repeats.empty()) << "values equal to the code's defaults:" << lines(repeats);
  }
}

// The check itself, at its edge: the default written another way is found, with its file and
// line; a value just beside it is not.
TEST(ShippedCfg, ARepeatedDefaultIsNamedWithItsFileAndLine) {
  auto cfgOf = [](const std::string& value) {
    return star::parseComponentConfigText(
               "<component name=\"ArmDriver\">\n"
               "  <activity name=\"ToolControlActivity\">\n"
               "    <properties><property name=\"JointStateTimeout\">" +
                   value + "</property></properties>\n  </activity>\n</component>\n",
               "cfg.xml")
        .value();
  };
  const auto same = repeatedDefaults(cfgOf("5e-1"), "arm_driver");
  ASSERT_EQ(same.size(), 1u) << lines(same);
  EXPECT_EQ(*same.begin(), "cfg.xml:3: ToolControlActivity.JointStateTimeout=5e-1 is the default");
  EXPECT_TRUE(repeatedDefaults(cfgOf("0.5001"), "arm_driver").empty());
  // No such component: said, not passed over.
  EXPECT_EQ(repeatedDefaults(cfgOf("0.5"), "no_such_component").size(), 1u);
}

}  // namespace
