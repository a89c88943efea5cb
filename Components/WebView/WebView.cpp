// WebView: the arm in the browser. An HTTP server on its own threads serves a page that draws
// the arm from the URDF the kinematics uses, the scene the collision check uses, the plan, the
// motion and the status, and lets a user Plan, Execute, Stop and Recover. It is a component like
// any other: it subscribes to the driver's topics and publishes commands (tool_command, stop,
// recover); it never calls the driver. docs/webview.md.
#include <nlohmann/json.hpp>
#include <sstream>

#include "CommandDesk.hpp"
#include "EventHub.hpp"
#include "MessageJson.hpp"
#include "Token.hpp"
#include "WebServer.hpp"
#include "star/ArmKinematicsInterface.hpp"
#include "star/CollisionInterface.hpp"
#include "star/Component.hpp"
#include "star/Config.hpp"
#include "star/Plugin.hpp"
#include "star/XmlFile.hpp"
#include "star/manipulation_msgs/ArmStatus.hpp"
#include "star/manipulation_msgs/DriverCommands.hpp"
#include "star/manipulation_msgs/JogCommand.hpp"
#include "star/manipulation_msgs/JointState.hpp"
#include "star/manipulation_msgs/JointTrajectory.hpp"
#include "star/manipulation_msgs/PlannedTrajectory.hpp"
#include "star/manipulation_msgs/ToolMotionCommand.hpp"

namespace star::web_view {

namespace mm = manipulation_msgs;

struct WebViewProperties {
  const VProperty<std::string>& address;
  const VProperty<int>& port;
  const VProperty<std::string>& token;
  const VProperty<std::string>& tokenFile;
  const VProperty<int>& maxPages;
  const VProperty<double>& maxRate;
  const VProperty<double>& answerTimeout;
  const VProperty<std::string>& kinematicsCfg;
  const VProperty<std::string>& collisionCfg;
  const VProperty<std::string>& pageDir;
  const VProperty<std::string>& libraryDir;
  const VProperty<std::string>& allowedHosts;
};

namespace {

// Opened without blocking: a FIFO in the URDF's or the scene's place is refused, not waited on.
Expected<std::string> readFile(const std::string& path) { return readRegularFile(path, "file"); }

// What a plugin cfg file gives its plugin, defaults included: the plugin named by the file is
// made (not set up) and the file's properties applied to it, so that the page draws what the
// driver's plugin uses and no second copy of the plugin's defaults lives here.
template <class Interface>
Expected<std::shared_ptr<Interface>> pluginOf(const std::string& property,
                                              const std::string& name) {
  auto path = findConfigFile(name);
  if (!path) return Status::Failure("property " + property + ": " + path.message());
  auto cfg = parseFunctionalityConfig(path.value());
  if (!cfg) return Status::Failure("property " + property + ": " + cfg.message());
  if (cfg->plugin.empty())
    return Status::Failure("property " + property + ": " + path.value() +
                           " names no plugin (<functionality plugin=\"...\">)");
  PluginLoader loader(PluginLoader::searchPathFromEnvironment());
  auto made = loader.create<Interface>(cfg->plugin);
  if (!made) return Status::Failure("property " + property + ": " + made.message());
  if (Status s =
          applyProperties(made.value()->properties(), cfg->properties, "plugin " + cfg->plugin);
      !s)
    return Status::Failure("property " + property + ": " + s.message());
  return made.value();
}

// A property the plugin is known to have (a missing one is a programming error, said in text).
std::string valueOf(Functionality& f, const char* name) {
  const PropertyBase* p = f.properties().find(name);
  return p ? p->valueText() : std::string("(no property ") + name + ")";
}

}  // namespace

class WebViewActivity final : public SporadicActivity {
 public:
  WebViewActivity(StarComponent& owner, WebViewProperties p)
      : SporadicActivity(owner, "WebViewActivity"), p_(p) {
    registerSubscriber(jointState_, [](VariantActivity* va) {
      static_cast<WebViewActivity*>(va)->onJointState();
    });
    registerSubscriber(status_,
                       [](VariantActivity* va) { static_cast<WebViewActivity*>(va)->onStatus(); });
    registerSubscriber(planned_,
                       [](VariantActivity* va) { static_cast<WebViewActivity*>(va)->onPlanned(); });
    registerSubscriber(sent_,
                       [](VariantActivity* va) { static_cast<WebViewActivity*>(va)->onSent(); });
    registerSubscriber(commands_,
                       [](VariantActivity* va) { static_cast<WebViewActivity*>(va)->onCommand(); });
    registerPublisher(commandOut_, stopOut_, recoverOut_, jogOut_);
  }
  const std::string& url() const { return url_; }

 protected:
  // Everything that can be wrong in the cfg is found here, before anything starts.
  Status configureHook() override {
    if (!clock().isRealTime())
      return Status::Failure(
          "the web view runs on the real-time clock only: on --clock simulated the arm would "
          "move faster than any page can follow (run without --clock simulated)");
    auto token = resolveToken(p_.token(), p_.tokenFile());
    if (!token) return token.status();
    token_ = token.value();

    auto kin = pluginOf<ArmKinematicsInterface>("KinematicsCfg", p_.kinematicsCfg());
    if (!kin) return kin.status();
    auto col = pluginOf<CollisionInterface>("CollisionCfg", p_.collisionCfg());
    if (!col) return col.status();
    auto urdfPath = findConfigFile(valueOf(*kin.value(), "Urdf"));
    if (!urdfPath) return Status::Failure("the kinematics' Urdf: " + urdfPath.message());
    auto urdf = readFile(urdfPath.value());
    if (!urdf) return urdf.status();
    urdf_ = urdf.value();
    const std::string sceneName = valueOf(*col.value(), "Scene");
    scene_ = "<scene/>";  // Scene empty: no obstacles, as for the collision check
    if (!sceneName.empty()) {
      auto scenePath = findConfigFile(sceneName);
      if (!scenePath) return Status::Failure("the collision check's Scene: " + scenePath.message());
      auto scene = readFile(scenePath.value());
      if (!scene) return scene.status();
      scene_ = scene.value();
    }
    double padding = 0;  // a collision plugin without a Padding draws none
    (void)PropertyCodec<double>::parse(valueOf(*col.value(), "Padding"), padding);
    info_ =
        nlohmann::json{
            {"urdf", "/robot.urdf"},
            {"urdf_file", urdfPath.value()},
            {"base_link", valueOf(*kin.value(), "BaseLink")},
            {"tip_link", valueOf(*kin.value(), "TipLink")},
            {"scene", "/scene.xml"},
            {"scene_file", sceneName},
            {"padding_m", padding},
            {"max_rate_hz", p_.maxRate()},
            {"commands_need_token", {"plan", "execute", "jog", "recover"}},
        }
            .dump();
    return Status::Ok();
  }

  Status startHook() override {
    desk_.reopen();
    hub_.reopen();
    WebServerConfig c;
    c.address = p_.address();
    c.port = p_.port();
    c.token = token_;
    c.maxStreams = p_.maxPages();
    c.minInterval = std::chrono::milliseconds(int(std::ceil(1000.0 / p_.maxRate())));
    c.answerTimeout = std::chrono::milliseconds(int(1000 * p_.answerTimeout()));
    c.pageDir = p_.pageDir().empty() ? STAR_WEB_PAGE_DIR : p_.pageDir();
    c.libraryDir = p_.libraryDir().empty() ? STAR_WEB_LIBRARY_DIR : p_.libraryDir();
    c.urdf = urdf_;
    c.scene = scene_;
    c.info = info_;
    std::istringstream names(p_.allowedHosts());
    for (std::string n; names >> n;) c.hostNames.push_back(n);
    server_ = std::make_unique<WebServer>(
        hub_, desk_, CommandPorts{clock(), commandOut_, stopOut_, recoverOut_, jogOut_, joints_},
        logger());
    if (Status s = server_->start(c); !s) return s;
    const bool everywhere = c.address == "0.0.0.0" || c.address == "::";
    const std::string host = everywhere ? "localhost" : c.address;
    url_ = "http://" + host + ":" + std::to_string(server_->port()) + "/?token=" + token_;
    logger()->info("web view: open {}", url_);
    if (everywhere)
      logger()->warn(
          "web view: listening on every interface ({}): whoever reaches port {} sees the arm and "
          "can stop it; moving it needs the token (docs/webview.md)",
          c.address, server_->port());
    return Status::Ok();
  }

  Status stopHook() override {
    // Wake every stream and waiting request first: the server waits for them.
    hub_.close();
    desk_.close();
    if (server_) server_->stop();
    server_.reset();
    return Status::Ok();
  }

 private:
  void onJointState() {
    if (jointState_.read(js_) == ReadResult::NoData) return;
    joints_.store(js_.positions.size());
    hub_.publishLatest("joint_state", toJson(js_).dump());
  }
  void onStatus() {
    mm::ArmStatus s;
    while (status_.read(s) == ReadResult::NewData) {
      desk_.onStatus(s);
      hub_.publishEvery("arm_status", toJson(s).dump());
    }
  }
  void onPlanned() {
    mm::PlannedTrajectory p;
    while (planned_.read(p) == ReadResult::NewData) {
      const std::string json = toJson(p).dump();
      desk_.onPlanned(p.id, json);
      hub_.publishEvery("planned_trajectory", json);
    }
  }
  void onSent() {
    mm::JointTrajectory t;
    while (sent_.read(t) == ReadResult::NewData) {
      desk_.onSent(t.command_id);
      hub_.publishEvery("joint_trajectory", toJson(t).dump());
    }
  }
  void onCommand() {
    mm::ToolMotionCommand c;
    while (commands_.read(c) == ReadResult::NewData)
      hub_.publishEvery("tool_command", toJson(c).dump());
  }

  WebViewProperties p_;
  VSubscriber<mm::JointState> jointState_{"joint_state", Semantics::latest()};
  VSubscriber<mm::ArmStatus> status_{"arm_status", Semantics::queue(64)};
  VSubscriber<mm::PlannedTrajectory> planned_{"planned_trajectory", Semantics::queue(8)};
  VSubscriber<mm::JointTrajectory> sent_{"joint_trajectory", Semantics::queue(8)};
  VSubscriber<mm::ToolMotionCommand> commands_{"tool_command", Semantics::queue(32)};
  VPublisher<mm::ToolMotionCommand> commandOut_{"tool_command"};
  VPublisher<mm::StopCommand> stopOut_{"stop"};
  VPublisher<mm::RecoverCommand> recoverOut_{"recover"};
  VPublisher<mm::JogCommand> jogOut_{"jog_command"};
  std::atomic<size_t> joints_{0};  // of the latest joint_state, for the jog's check

  EventHub hub_{256};
  CommandDesk desk_;
  std::unique_ptr<WebServer> server_;
  mm::JointState js_;
  std::string token_, urdf_, scene_, info_, url_;
};

class WebView final : public StarComponent {
 public:
  WebView() {
    registerProperty(address_, port_, token_, tokenFile_, maxPages_, maxRate_, answerTimeout_,
                     kinematicsCfg_, collisionCfg_, pageDir_, libraryDir_, allowedHosts_);
  }
  void addResultFields(nlohmann::json& fields) override { fields["web_view_url"] = view_.url(); }

 private:
  VProperty<std::string> address_{"Address", "127.0.0.1", "",
                                  "the address to listen on: loopback unless you mean to expose "
                                  "the arm (0.0.0.0: every interface)"};
  VProperty<int> port_{"Port", 8080, "", "the TCP port; 0 picks a free one",
                       valid::inRange(0, 65535)};
  VProperty<std::string> token_{"Token", "", "",
                                "the token Plan, Execute and Recover need (at least 16 of "
                                "[A-Za-z0-9_-]); empty: TokenFile, or a random one per run"};
  VProperty<std::string> tokenFile_{"TokenFile", "", "",
                                    "a file holding the token; created with a random one if it "
                                    "does not exist"};
  VProperty<int> maxPages_{"MaxPages", 8, "", "pages that may stream at once",
                           valid::inRange(1, 64)};
  VProperty<double> maxRate_{"MaxRate", 60, "Hz",
                             "the most events of a stream a page gets a second",
                             valid::inRange(1.0, 60.0)};
  VProperty<double> answerTimeout_{"AnswerTimeout", 20, "s",
                                   "how long Plan and Execute wait for the driver's answer",
                                   valid::inRange(0.1, 600.0)};
  VProperty<std::string> kinematicsCfg_{"KinematicsCfg", "plugins/arm_prob3_kinematics.xml", "",
                                        "the driver's kinematics cfg: its Urdf, BaseLink and "
                                        "TipLink are what the page draws"};
  VProperty<std::string> collisionCfg_{"CollisionCfg", "plugins/fcl_collision.xml", "",
                                       "the driver's collision cfg: its Scene and Padding are "
                                       "what the page draws"};
  VProperty<std::string> pageDir_{"PageDir", "", "",
                                  "the page's sources (empty: Components/WebView/page)"};
  VProperty<std::string> libraryDir_{"LibraryDir", "", "",
                                     "the page's npm packages (empty: build/web/node_modules)"};
  VProperty<std::string> allowedHosts_{
      "AllowedHosts", "", "",
      "names (space separated) besides 127.0.0.1, localhost and [::1] by which browsers may reach "
      "the view, e.g. this machine's name when Address is 0.0.0.0; a request whose Host header "
      "names none of them is refused"};
  WebViewActivity view_{*this,
                        {address_, port_, token_, tokenFile_, maxPages_, maxRate_, answerTimeout_,
                         kinematicsCfg_, collisionCfg_, pageDir_, libraryDir_, allowedHosts_}};
};

}  // namespace star::web_view

STAR_EXPORT_COMPONENT(star::web_view::WebView)
