<?xml version="1.0"?>
<!-- JointRecorder: what star-deploy --record FILE.csv adds to a deployment (docs/application.md,
     recording): every joint_state of the driver, with its arm_status, into File. -->
<component name="JointRecorder">
  <activity name="RecordActivity">
    <subscribers>
      <subscriber name="joint_state" topic="joint_state" semantics="queue(1024)"/>
      <subscriber name="arm_status" topic="arm_status" semantics="queue(64)"/>
    </subscribers>
  </activity>
</component>
