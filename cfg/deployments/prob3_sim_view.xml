<?xml version="1.0"?>
<!-- The simulated P-Rob 3 with the web view: ArmDriver (KDL kinematics, simulated arm) and
     WebView in one process, on the real-time clock, up until Ctrl-C (SIGINT) or SIGTERM; the
     URL with the token is printed at start. It refuses clock simulated: the arm would run
     ahead of the page. A fault does not end it (Recover on the page). docs/webview.md. -->
<deployment name="prob3_sim_view">
  <component name="ArmDriver" library="arm_driver" cfg="ArmDriver.xml">
    <activity name="JointControlActivity">
      <!-- A fault holds the arm (trajectories refused) until Recover on the page. -->
      <properties><property name="EndOnFault">false</property></properties>
    </activity>
  </component>
  <component name="WebView" library="web_view" cfg="WebView.xml"/>
</deployment>
