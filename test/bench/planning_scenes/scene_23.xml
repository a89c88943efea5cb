<?xml version="1.0"?>
<!-- Written by make_scenes.py: a planning benchmark scene. -->
<scene>
  <halfspace name="table" normal="0 0 1" offset="0"/>
  <box name="cup_front" size="0.020 0.206 0.110" xyz="0.438 0.000 0.225"/>
  <box name="cup_back" size="0.020 0.206 0.110" xyz="0.352 0.000 0.225"/>
  <box name="cup_left" size="0.066 0.020 0.110" xyz="0.395 0.093 0.225"/>
  <box name="cup_right" size="0.066 0.020 0.110" xyz="0.395 -0.093 0.225"/>
  <box name="cup_floor" size="0.066 0.166 0.031" xyz="0.395 0.000 0.185"/>
</scene>
