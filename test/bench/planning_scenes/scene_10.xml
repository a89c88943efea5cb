<?xml version="1.0"?>
<!-- Written by make_scenes.py: a planning benchmark scene. -->
<scene>
  <halfspace name="table" normal="0 0 1" offset="0"/>
  <box name="post" size="0.137 0.137 0.445" xyz="0.606 -0.128 0.223"/>
  <box name="block" size="0.122 0.122 0.463" xyz="0.525 -0.362 0.231"/>
</scene>
