<?xml version="1.0"?>
<!-- Written by make_scenes.py: a planning benchmark scene. -->
<scene>
  <halfspace name="table" normal="0 0 1" offset="0"/>
  <box name="post" size="0.135 0.135 0.588" xyz="0.515 -0.474 0.294"/>
  <box name="block" size="0.106 0.106 0.690" xyz="0.638 -0.264 0.345"/>
</scene>
