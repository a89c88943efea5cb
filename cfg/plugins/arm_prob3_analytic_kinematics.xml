<?xml version="1.0"?>
<!-- The closed-form kinematics plugin's shipped properties. Every one is at the default its code declares
     (docs/configuration.md lists them), so none is written out: a cfg sets only what differs
     from the default. A change to the shipped plugin goes here. -->
<functionality plugin="arm_prob3_analytic_kinematics">
</functionality>
