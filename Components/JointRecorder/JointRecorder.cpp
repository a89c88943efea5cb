// JointRecorder: the measured joints of every driver cycle into a CSV file (time, q1..qN, the
// driver's state and reason), so that any run can be plotted. `star-deploy --record FILE.csv`
// adds it to a deployment; it only listens (joint_state, arm_status), so recording changes
// nothing the driver does, and it records a driver in another process just as well.
#include <nlohmann/json.hpp>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "star/Component.hpp"
#include "star/manipulation_msgs/ArmStatus.hpp"
#include "star/manipulation_msgs/JointState.hpp"

namespace star::recording {

namespace mm = manipulation_msgs;

namespace {

// A CSV field: quoted, its quotes doubled (a reason may hold commas and quotes).
std::string csvField(const std::string& text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '"') out += '"';
    out += (c == '\n' || c == '\r') ? ' ' : c;
  }
  return out + "\"";
}

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};

}  // namespace

class RecordActivity final : public SporadicActivity {
 public:
  explicit RecordActivity(StarComponent& owner) : SporadicActivity(owner, "RecordActivity") {
    registerProperty(file_);
    registerSubscriber(jointState_,
                       [](VariantActivity* va) { static_cast<RecordActivity*>(va)->onJoints(); });
    registerSubscriber(status_,
                       [](VariantActivity* va) { static_cast<RecordActivity*>(va)->onStatus(); });
  }

  uint64_t rows() const { return rows_; }
  uint64_t dropped() const { return jointState_.dropped(); }
  const std::string& file() const { return file_(); }

 protected:
  // Opened before anything starts: a path that cannot be written ends the run at once, before
  // the arm moves, instead of after a run nobody can plot.
  Status configureHook() override {
    out_.reset(std::fopen(file_().c_str(), "w"));
    if (!out_)
      return Status::Failure("property File: cannot write '" + file_() +
                             "': " + std::strerror(errno));
    return Status::Ok();
  }
  Status stopHook() override {
    onStatus();
    writeHeld();
    if (out_ && std::fflush(out_.get()) != 0)
      return Status::Failure("recording to '" + file_() + "': " + std::strerror(errno));
    return Status::Ok();
  }

 private:
  void onStatus() {
    mm::ArmStatus s;
    while (status_.read(s) == ReadResult::NewData) {
      state_ = toString(s.state);
      reason_ = csvField(s.reason);
    }
    if (!unknown()) writeHeld();
  }

  void onJoints() {
    onStatus();  // the state each row names is the newest the driver had said
    mm::JointState js;
    while (jointState_.read(js) == ReadResult::NewData) {
      // The driver says its first state just after its first joints (a listener that waits for
      // Idle may then rely on a joint state): rows until then wait for it, so that the first
      // row names the state of its cycle, not "unknown". A driver that says nothing (its status
      // not connected) gets its rows written after a few, as unknown.
      if (unknown() && held_.size() < kHoldRows) {
        held_.push_back(js);
        continue;
      }
      writeHeld();
      writeRow(js);
    }
  }

  bool unknown() const { return state_ == kUnknown; }

  void writeHeld() {
    for (const mm::JointState& js : held_) writeRow(js);
    held_.clear();
  }

  void writeRow(const mm::JointState& js) {
    if (!out_) return;
    if (columns_ == 0) {
      columns_ = js.positions.size();
      std::fputs("time_s", out_.get());
      for (size_t j = 0; j < columns_; ++j) std::fprintf(out_.get(), ",q%zu", j + 1);
      std::fputs(",state,reason\n", out_.get());
    }
    if (js.positions.size() != columns_) return;  // never a row under the wrong header
    std::fprintf(out_.get(), "%.6f", js.stamp);
    for (double q : js.positions) std::fprintf(out_.get(), ",%.9g", q);
    std::fprintf(out_.get(), ",%s,%s\n", state_.c_str(), reason_.c_str());
    ++rows_;
  }

  VProperty<std::string> file_{
      "File", "", "", "the CSV file to write (replaced if it exists)", {}, Need::Required};
  // Every sample: the driver publishes one per cycle, and a plot wants each.
  VSubscriber<mm::JointState> jointState_{"joint_state", Semantics::queue(1024)};
  VSubscriber<mm::ArmStatus> status_{"arm_status", Semantics::queue(64)};
  std::unique_ptr<std::FILE, FileCloser> out_;
  size_t columns_ = 0;
  uint64_t rows_ = 0;
  static constexpr const char* kUnknown = "unknown";
  static constexpr size_t kHoldRows = 16;
  std::vector<mm::JointState> held_;
  std::string state_ = kUnknown, reason_ = "\"\"";
};

class JointRecorder final : public StarComponent {
 public:
  void addResultFields(nlohmann::json& fields) override {
    fields["recorded_rows"] = record_.rows();
    fields["recorded_dropped"] = record_.dropped();
    fields["recorded_file"] = record_.file();
  }

 private:
  RecordActivity record_{*this};
};

}  // namespace star::recording

STAR_EXPORT_COMPONENT(star::recording::JointRecorder)
