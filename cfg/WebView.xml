<?xml version="1.0"?>
<!-- WebView: the arm in the browser (docs/webview.md). Loopback only unless Address says
     otherwise; Plan, Execute and Recover need the token printed with the URL. -->
<component name="WebView">
  <activity name="WebViewActivity">
    <publishers>
      <publisher name="tool_command" topic="tool_command"/>
      <publisher name="stop" topic="stop"/>
      <publisher name="recover" topic="recover"/>
      <publisher name="jog_command" topic="jog_command"/>
    </publishers>
    <subscribers>
      <subscriber name="joint_state" topic="joint_state" semantics="latest"/>
      <subscriber name="arm_status" topic="arm_status" semantics="queue(64)"/>
      <subscriber name="planned_trajectory" topic="planned_trajectory" semantics="queue(8)"/>
      <subscriber name="joint_trajectory" topic="joint_trajectory" semantics="queue(8)"/>
      <subscriber name="tool_command" topic="tool_command" semantics="queue(32)"/>
    </subscribers>
  </activity>
</component>
