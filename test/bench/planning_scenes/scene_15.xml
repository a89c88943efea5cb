<?xml version="1.0"?>
<!-- Written by make_scenes.py: a planning benchmark scene. -->
<scene>
  <halfspace name="table" normal="0 0 1" offset="0"/>
  <box name="post" size="0.118 0.118 0.255" xyz="0.499 -0.424 0.128"/>
  <box name="block" size="0.108 0.108 0.260" xyz="0.249 -0.595 0.130"/>
</scene>
