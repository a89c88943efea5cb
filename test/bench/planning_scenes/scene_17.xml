<?xml version="1.0"?>
<!-- Written by make_scenes.py: a planning benchmark scene. -->
<scene>
  <halfspace name="table" normal="0 0 1" offset="0"/>
  <box name="post" size="0.094 0.094 0.249" xyz="0.462 0.240 0.125"/>
  <box name="block" size="0.114 0.114 0.273" xyz="0.455 0.352 0.137"/>
</scene>
