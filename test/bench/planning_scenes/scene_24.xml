<?xml version="1.0"?>
<!-- Written by make_scenes.py: a planning benchmark scene. -->
<scene>
  <halfspace name="table" normal="0 0 1" offset="0"/>
  <box name="cup_front" size="0.020 0.210 0.110" xyz="0.440 0.000 0.225"/>
  <box name="cup_back" size="0.020 0.210 0.110" xyz="0.350 0.000 0.225"/>
  <box name="cup_left" size="0.070 0.020 0.110" xyz="0.395 0.095 0.225"/>
  <box name="cup_right" size="0.070 0.020 0.110" xyz="0.395 -0.095 0.225"/>
  <box name="cup_floor" size="0.070 0.170 0.029" xyz="0.395 0.000 0.184"/>
</scene>
