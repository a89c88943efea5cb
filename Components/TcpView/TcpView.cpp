// TcpView: what the arm does, for a viewer (RViz through the ROS transport, or any subscriber):
// the robot's model, its joint states, the tool's planned path and executed trace, the goal and
// the scene. It only watches; the driver never depends on it.
#include <nlohmann/json.hpp>

#include "TcpViewActivity.hpp"

namespace star::tcp_view {

class TcpView final : public StarComponent {
 public:
  void addResultFields(nlohmann::json& fields) override {
    fields["view_plans_shown"] = view_.plansShown();
    fields["view_trace_points"] = view_.tracePoints();
  }

 private:
  TcpViewActivity view_{*this};
};

}  // namespace star::tcp_view

STAR_EXPORT_COMPONENT(star::tcp_view::TcpView)
