<?xml version="1.0"?>
<!-- The web view of a driver in another process (or on another machine): WebView alone, every
     port on ROS topics (transport "ros"), beside prob3_ros_driver.xml. Needs ROS_MASTER_URI;
     up until Ctrl-C. It draws the URDF and scene of this machine's cfg: they must be the
     driver's. docs/webview.md. -->
<deployment name="prob3_ros_view">
  <component name="WebView" library="web_view" cfg="WebView.xml">
    <activity name="WebViewActivity">
      <publishers>
        <publisher name="tool_command" transport="ros"/>
        <publisher name="stop" transport="ros"/>
        <publisher name="recover" transport="ros"/>
        <publisher name="jog_command" transport="ros"/>
      </publishers>
      <subscribers>
        <subscriber name="joint_state" transport="ros"/>
        <subscriber name="arm_status" transport="ros"/>
        <subscriber name="planned_trajectory" transport="ros"/>
        <subscriber name="joint_trajectory" transport="ros"/>
        <subscriber name="tool_command" transport="ros"/>
      </subscribers>
    </activity>
  </component>
</deployment>
